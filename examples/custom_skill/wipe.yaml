# custom_skill: wipe the table behind the wall, then come back. The domain
# (domain.pddl) is the shipped one with a `wipe` action; custom_skill.cpp
# registers the skill that refines it. The board standing in the wall's
# opening is movable: the wipe skill's drives are the engine's, so the robot
# weighs the detour round the wall's end against moving the board.
robot:
  urdf: ../robots/mobile_manipulator/mobile_manipulator.urdf
  base: [-3, 0, 0]
  arm_root: arm_base_link
  tool: tool_link
  gripper: [left_finger_joint]
  base_velocity: {linear: 0.5, angular: 1.0}
  base_acceleration: {linear: 0.5, angular: 1.0}
workspace: {x: [-5, 5], y: [-5, 5]}
objects:
  - {name: board, shape: box, size: [0.08, 1.1, 0.5], pose: [0, 0, 0.251, 0], movable: true, graspable: true, mass: 1.5}
  - {name: wall_south, shape: box, size: [0.3, 3.9, 1.0], pose: [0, -2.55, 0.5, 0], movable: false}
  - {name: wall_north, shape: box, size: [0.3, 3.9, 1.0], pose: [0, 2.55, 0.5, 0], movable: false}
  - {name: table, shape: box, size: [0.8, 1.2, 0.7], pose: [3, 0, 0.35, 0]}
surfaces:
  - {name: table_top, object: table}
locations:
  - {name: start, base: [-3, 0, 0]}
task:
  domain: domain.pddl
  goal: "(and (wiped table_top) (robot-at start))"
durations: {grasp: 2.0, release: 1.5}
