# NAMO, a sofa in the doorway with a cabinet right behind it: pushed through
# it would stop against the cabinet, still in the doorway, so the robot pulls
# it back out into the first room: the wall has no other opening.
# `movable: true`: the sofa is far wider than the gripper opens, so it may be
# pushed or pulled.
robot:
  urdf: ../robots/mobile_manipulator/mobile_manipulator.urdf
  base: [-3, 0, 0]
  arm_root: arm_base_link
  tool: tool_link
  gripper: [left_finger_joint]
  base_velocity: {linear: 0.5, angular: 1.0}
  base_acceleration: {linear: 0.5, angular: 1.0}
workspace: {x: [-5, 5], y: [-7.5, 7.5]}
objects:
  - {name: sofa, shape: box, size: [0.7, 1.6, 0.8], pose: [0, 0, 0.4, 0], movable: true, mass: 30, friction: 0.5}
  - {name: cabinet, shape: box, size: [0.4, 1.2, 1.2], pose: [1.6, 0, 0.6, 0], movable: false}
  - {name: wall_south, shape: box, size: [0.3, 6.60, 1.0], pose: [0, -4.2, 0.5, 0], movable: false}
  - {name: wall_north, shape: box, size: [0.3, 6.60, 1.0], pose: [0, 4.2, 0.5, 0], movable: false}
locations:
  - {name: start, base: [-3, 0, 0]}
  - {name: goal, base: [3, 0, 0]}
task:
  domain: ../../pddl/mobile_manipulator/domain.pddl
  goal: "(robot-at goal)"
durations: {grasp: 2.0, release: 1.5}
