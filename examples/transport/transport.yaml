# Move a can from one table to another. On the first table the can stands in
# a ring of four cups, the one in front of it blocking every side grasp from
# the robot's side; a second table holds distractors that are in nobody's way.
# Goal: the can on the second table's top, then the robot back at the start.
robot:
  urdf: ../robots/mobile_manipulator/mobile_manipulator.urdf
  base: [0, 0, 0]
  arm_root: arm_base_link
  tool: tool_link
  gripper: [left_finger_joint]
workspace: {x: [-3, 3.5], y: [-3, 3]}
objects:
  - {name: table1, shape: box, size: [0.5, 1.2, 0.7], pose: [1.6, 0, 0.35, 0]}
  - {name: table2, shape: box, size: [1.2, 0.5, 0.7], pose: [0, 2.2, 0.35, 0]}
  - {name: table3, shape: box, size: [0.5, 0.8, 0.7], pose: [-2.2, -1.5, 0.35, 0]}
  - {name: can, shape: cylinder, radius: 0.033, length: 0.12, pose: [1.55, 0, 0.761, 0], movable: true, mass: 0.35}
  # The ring round the can: in front (robot side), behind, left and right.
  - {name: cup_front, shape: cylinder, radius: 0.035, length: 0.1, pose: [1.45, 0, 0.751, 0], movable: true, mass: 0.2}
  - {name: cup_back, shape: cylinder, radius: 0.035, length: 0.1, pose: [1.66, 0, 0.751, 0], movable: true, mass: 0.2}
  - {name: cup_left, shape: cylinder, radius: 0.035, length: 0.1, pose: [1.55, 0.11, 0.751, 0], movable: true, mass: 0.2}
  - {name: cup_right, shape: cylinder, radius: 0.035, length: 0.1, pose: [1.55, -0.11, 0.751, 0], movable: true, mass: 0.2}
  # Distractors on the third table.
  - {name: mug1, shape: cylinder, radius: 0.04, length: 0.1, pose: [-2.2, -1.7, 0.751, 0], movable: true, mass: 0.3}
  - {name: mug2, shape: cylinder, radius: 0.04, length: 0.1, pose: [-2.2, -1.3, 0.751, 0], movable: true, mass: 0.3}
surfaces:
  - {name: table1_top, object: table1}
  - {name: table2_top, object: table2}
  - {name: table3_top, object: table3}
locations:
  - {name: start, base: [0, 0, 0]}
task:
  domain: ../../pddl/mobile_manipulator/domain.pddl
  goal: "(and (on can table2_top) (robot-at start))"
durations: {grasp: 2.0, release: 1.5}
