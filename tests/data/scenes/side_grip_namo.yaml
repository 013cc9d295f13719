# NAMO with a robot unlike the shipped one (tests/data/robots/side_grip): its
# hand approaches along x and closes along z, its arm, gripper, disabled pairs
# and named poses come from its SRDF. The board in the doorway is picked and
# put aside; the detour is 7 m.
robot:
  urdf: ../robots/side_grip/side_grip.urdf
  srdf: ../robots/side_grip/side_grip.srdf
  base: [-3, 0, 0]
  tool: {link: hand, approach: x, closing: z, xyz: [0.04, 0, 0]}
  poses: {tucked: stow, carry: transport}
workspace: {x: [-5, 5], y: [-7.5, 7.5]}
objects:
  - {name: board, shape: box, size: [0.08, 1.1, 0.5], pose: [0, 0, 0.251, 0], movable: true, mass: 1.5}
  - {name: wall_south, shape: box, size: [0.3, 6.90, 1.0], pose: [0, -4.05, 0.5, 0], movable: false}
  - {name: wall_north, shape: box, size: [0.3, 5.90, 1.0], pose: [0, 3.55, 0.5, 0], movable: false}
locations:
  - {name: start, base: [-3, 0, 0]}
  - {name: goal, base: [3, 0, 0]}
task:
  domain: ../../../pddl/mobile_manipulator/domain.pddl
  goal: "(robot-at goal)"
