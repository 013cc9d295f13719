# NAMO in the right order (Stilman's keyhole): a crate that can only be pushed
# (no handle) stands before the doorway, a cabinet behind the doorway stops it
# going through, so it must go north along the wall; a box stands there, and
# also fills the place the robot would push the crate south from. The box
# must be pulled away first, then the crate pushed north. The far opening is
# 11 m north.
robot:
  urdf: ../robots/mobile_manipulator/mobile_manipulator.urdf
  base: [-3, 0, 0]
  arm_root: arm_base_link
  tool: tool_link
  gripper: [left_finger_joint]
  base_velocity: {linear: 0.5, angular: 1.0}
  base_acceleration: {linear: 0.5, angular: 1.0}
workspace: {x: [-5, 5], y: [-7.5, 12]}
objects:
  - {name: crate, shape: box, size: [0.8, 1.0, 0.8], pose: [-0.6, 0, 0.4, 0], movable: [push], mass: 20, friction: 0.5}
  - {name: box, shape: box, size: [0.6, 0.6, 0.6], pose: [-0.6, 1.3, 0.3, 0], movable: true, mass: 8, friction: 0.4}
  - {name: cabinet, shape: box, size: [0.4, 1.6, 1.2], pose: [1.6, 0, 0.6, 0], movable: true, mass: 200}
  - {name: wall_south, shape: box, size: [0.3, 6.75, 1.0], pose: [0, -4.125, 0.5, 0], movable: false}
  - {name: wall_north, shape: box, size: [0.3, 10.25, 1.0], pose: [0, 5.875, 0.5, 0], movable: false}
locations:
  - {name: start, base: [-3, 0, 0]}
  - {name: goal, base: [3, 0, 0]}
task:
  domain: ../../pddl/mobile_manipulator/domain.pddl
  goal: "(robot-at goal)"
durations: {grasp: 2.0, release: 1.5}
