# NAMO, a heavy crate in the doorway: too wide for the gripper, so the robot
# pushes it through (or drives round by the far opening, 7 m north).
robot:
  urdf: ../robots/mobile_manipulator/mobile_manipulator.urdf
  base: [-3, 0, 0]
  arm_root: arm_base_link
  tool: tool_link
  gripper: [left_finger_joint]
  base_velocity: {linear: 0.5, angular: 1.0}
  base_acceleration: {linear: 0.5, angular: 1.0}
  push_speed: 0.25
  push_force: 250
workspace: {x: [-5, 5], y: [-7.5, 7.5]}
objects:
  # 40 kg on a 0.4 friction coefficient: 157 N of sliding friction.
  - {name: crate, shape: box, size: [0.8, 0.8, 0.6], pose: [0, 0, 0.3, 0], movable: [push], mass: 40, friction: 0.4}
  - {name: wall_south, shape: box, size: [0.3, 6.90, 1.0], pose: [0, -4.05, 0.5, 0], movable: false}
  - {name: wall_north, shape: box, size: [0.3, 5.90, 1.0], pose: [0, 3.55, 0.5, 0], movable: false}
locations:
  - {name: start, base: [-3, 0, 0]}
  - {name: goal, base: [3, 0, 0]}
task:
  domain: ../../pddl/mobile_manipulator/domain.pddl
  goal: "(robot-at goal)"
durations: {grasp: 2.0, release: 1.5}
