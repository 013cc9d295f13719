# NAMO, every way blocked: the board must be moved.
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
  # A light board standing in the middle opening of the dividing wall.
  - {name: board, shape: box, size: [0.08, 1.1, 0.5], pose: [0, 0, 0.251, 0], movable: true, graspable: true, mass: 1.5}
  - {name: wall_south, shape: box, size: [0.3, 6.90, 1.0], pose: [0, -4.05, 0.5, 0], movable: false}
  - {name: wall_north, shape: box, size: [0.3, 6.90, 1.0], pose: [0, 4.05, 0.5, 0], movable: false}
locations:
  - {name: start, base: [-3, 0, 0]}
  - {name: goal, base: [3, 0, 0]}
task:
  domain: ../../pddl/mobile_manipulator/domain.pddl
  goal: "(robot-at goal)"
durations: {grasp: 2.0, release: 1.5}
