# A can on an open table, and a contemplated event: a cup may stand in front of
# it on the robot's side, hiding it from the side grasps the can allows. The
# conditional plan picks the can directly and has a branch, planned in
# advance, that first moves the cup aside.
robot:
  urdf: ../robots/mobile_manipulator/mobile_manipulator.urdf
  base: [-1.0, 0, 0]
  arm_root: arm_base_link
  tool: tool_link
  gripper: [left_finger_joint]
workspace: {x: [-3, 3], y: [-2.5, 2.5]}
objects:
  - {name: table, shape: box, size: [0.5, 1.2, 0.7], pose: [1.35, 0, 0.35, 0]}
  - {name: can, shape: cylinder, radius: 0.033, length: 0.12, pose: [1.3, 0, 0.761, 0], movable: true, mass: 0.35}
surfaces:
  - {name: table_top, object: table}
locations:
  - {name: start, base: [-1.0, 0, 0]}
task:
  domain: ../../pddl/mobile_manipulator/domain.pddl
  goal: "(holding can)"
durations: {grasp: 2.0, release: 1.5}
contingencies:
  - event: occluded
    target: can
    probability: 0.4
    object: {name: cup, shape: cylinder, radius: 0.04, length: 0.1, pose: [1.19, 0, 0.751, 0], mass: 0.2}
