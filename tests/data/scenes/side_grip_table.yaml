# The table task with a robot unlike the shipped one (tests/data/robots/side_grip):
# its hand approaches along x and closes along z; arm, gripper, disabled pairs
# and named poses come from its SRDF. A can near the back of a table against a
# wall, a cup in front of it.
robot:
  urdf: ../robots/side_grip/side_grip.urdf
  srdf: ../robots/side_grip/side_grip.srdf
  base: [-1.5, 0, 0]
  tool: {link: hand, approach: x, closing: z, xyz: [0.04, 0, 0]}
  poses: {tucked: stow, carry: transport}
workspace: {x: [-3, 3], y: [-2.5, 2.5]}
objects:
  - {name: table, shape: box, size: [0.5, 1.2, 0.7], pose: [1.35, 0, 0.35, 0]}
  - {name: wall, shape: box, size: [0.1, 5.0, 1.5], pose: [1.66, 0, 0.75, 0]}
  - {name: can, shape: cylinder, radius: 0.033, length: 0.12, pose: [1.45, 0, 0.761, 0], movable: true, mass: 0.35}
  - {name: cup, shape: cylinder, radius: 0.04, length: 0.1, pose: [1.33, 0, 0.751, 0], movable: true, mass: 0.2}
surfaces:
  - {name: table_top, object: table}
locations:
  - {name: start, base: [-1.5, 0, 0]}
task:
  domain: ../../../pddl/mobile_manipulator/domain.pddl
  goal: "(holding can)"
