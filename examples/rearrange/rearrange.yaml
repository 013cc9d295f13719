# Rearrange: blue1 and blue2 go from the left table to the right one, green
# from the right table to the left one, and red, already on the right table,
# stays where it is. Then the robot drives back to the start. The task planner
# orders the picks and places; each is refined by its skill.
robot:
  urdf: ../robots/mobile_manipulator/mobile_manipulator.urdf
  base: [0, -1.2, 1.57]
  arm_root: arm_base_link
  tool: tool_link
  gripper: [left_finger_joint]
workspace: {x: [-3.5, 3.5], y: [-3, 3]}
objects:
  - {name: left_table, shape: box, size: [0.5, 1.0, 0.7], pose: [-1.8, 0.5, 0.35, 0]}
  - {name: right_table, shape: box, size: [0.5, 1.0, 0.7], pose: [1.8, 0.5, 0.35, 0]}
  - {name: blue1, shape: box, size: [0.05, 0.05, 0.1], pose: [-1.75, 0.3, 0.751, 0], movable: true, mass: 0.2}
  - {name: blue2, shape: box, size: [0.05, 0.05, 0.1], pose: [-1.75, 0.7, 0.751, 0], movable: true, mass: 0.2}
  - {name: green, shape: cylinder, radius: 0.03, length: 0.12, pose: [1.75, 0.8, 0.761, 0], movable: true, mass: 0.3}
  - {name: red, shape: cylinder, radius: 0.03, length: 0.12, pose: [1.75, 0.2, 0.761, 0], movable: true, mass: 0.3}
surfaces:
  - {name: left_top, object: left_table}
  - {name: right_top, object: right_table}
locations:
  - {name: start, base: [0, -1.2, 1.57]}
task:
  domain: ../../pddl/mobile_manipulator/domain.pddl
  goal: "(and (on blue1 right_top) (on blue2 right_top) (on green left_top) (on red right_top) (robot-at start))"
durations: {grasp: 2.0, release: 1.5}
