# NAMO, a blocker off the direct path: the doorway on the direct line holds a
# crate too heavy to move (90 kg: 530 N of friction, the robot pushes with
# 200 N); a side door 2.5 m north is closed by a light box. The straight path
# that ignores movables runs through the crate, so the way through the side
# door appears only once the crate counts as a wall. The far opening is 10 m north.
robot:
  urdf: ../robots/mobile_manipulator/mobile_manipulator.urdf
  base: [-3, 0, 0]
  arm_root: arm_base_link
  tool: tool_link
  gripper: [left_finger_joint]
  base_velocity: {linear: 0.5, angular: 1.0}
  base_acceleration: {linear: 0.5, angular: 1.0}
workspace: {x: [-5, 5], y: [-4, 12]}
objects:
  - {name: crate, shape: box, size: [0.8, 1.0, 0.8], pose: [-0.55, 0, 0.4, 0], movable: true, mass: 90, friction: 0.6}
  - {name: box, shape: box, size: [0.6, 0.9, 0.6], pose: [-0.5, 2.5, 0.3, 0], movable: true, mass: 10, friction: 0.4}
  - {name: wall_south, shape: box, size: [0.3, 3.40, 1.0], pose: [0, -2.3, 0.5, 0], movable: false}
  - {name: wall_mid, shape: box, size: [0.3, 1.40, 1.0], pose: [0, 1.25, 0.5, 0], movable: false}
  - {name: wall_north, shape: box, size: [0.3, 8.0, 1.0], pose: [0, 7.0, 0.5, 0], movable: false}
locations:
  - {name: start, base: [-3, 0, 0]}
  - {name: goal, base: [3, 0, 0]}
task:
  domain: ../../pddl/mobile_manipulator/domain.pddl
  goal: "(robot-at goal)"
durations: {grasp: 2.0, release: 1.5}
