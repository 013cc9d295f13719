# The cluttered table of examples/cluttered_table with one cup known in front
# of the can, and two contemplated events planned for in advance:
#  - a second cup may stand in front of the first, hiding the can (occluded);
#  - the gripper may still hold a mug when the robot reaches the table.
# Each becomes a branch of the conditional plan with its own effort; the
# report gives the expected and the worst-case effort over the branches.
robot:
  urdf: ../robots/mobile_manipulator/mobile_manipulator.urdf
  base: [-1.5, 0, 0]
  arm_root: arm_base_link
  tool: tool_link
  gripper: [left_finger_joint]
workspace: {x: [-3, 3], y: [-2.5, 2.5]}
objects:
  - {name: table, shape: box, size: [0.5, 1.2, 0.7], pose: [1.35, 0, 0.35, 0]}
  - {name: niche_back, shape: box, size: [0.03, 0.26, 0.3], pose: [1.6, 0, 0.851, 0]}
  - {name: niche_left, shape: box, size: [0.28, 0.02, 0.3], pose: [1.44, 0.11, 0.851, 0]}
  - {name: niche_right, shape: box, size: [0.28, 0.02, 0.3], pose: [1.44, -0.11, 0.851, 0]}
  - {name: can, shape: cylinder, radius: 0.033, length: 0.12, pose: [1.47, 0, 0.761, 0], movable: true, mass: 0.35}
  - {name: cup1, shape: cylinder, radius: 0.04, length: 0.1, pose: [1.25, 0, 0.751, 0], movable: true, mass: 0.2}
surfaces:
  - {name: table_top, object: table}
locations:
  - {name: start, base: [-1.5, 0, 0]}
task:
  domain: ../../pddl/mobile_manipulator/domain.pddl
  goal: "(holding can)"
durations: {grasp: 2.0, release: 1.5}
contingencies:
  - event: occluded
    target: can
    probability: 0.3
    object: {name: cup2, shape: cylinder, radius: 0.04, length: 0.1, pose: [1.15, 0, 0.751, 0], mass: 0.2}
  - event: gripper_not_empty
    probability: 0.1
    object: {name: mug, shape: cylinder, radius: 0.04, length: 0.1, mass: 0.3}
