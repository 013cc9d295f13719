# A can stands at the back of a niche on a table, behind two cups inside the niche that
# block every side grasp (with cup2 nearer the entrance moved alone, cup1 still blocks):
# the robot drives to the table, moves the cups aside, then picks the can.
robot:
  urdf: ../robots/mobile_manipulator/mobile_manipulator.urdf
  base: [-1.5, 0, 0]
  arm_root: arm_base_link
  tool: tool_link
  gripper: [left_finger_joint]
workspace: {x: [-3, 3], y: [-2.5, 2.5]}
objects:
  - {name: table, shape: box, size: [0.5, 1.2, 0.7], pose: [1.35, 0, 0.35, 0]}
  # The niche: a back board and two side boards on the table top.
  - {name: niche_back, shape: box, size: [0.03, 0.26, 0.3], pose: [1.45, 0, 0.851, 0]}
  - {name: niche_left, shape: box, size: [0.28, 0.02, 0.3], pose: [1.29, 0.11, 0.851, 0]}
  - {name: niche_right, shape: box, size: [0.28, 0.02, 0.3], pose: [1.29, -0.11, 0.851, 0]}
  - {name: can, shape: cylinder, radius: 0.033, length: 0.12, pose: [1.39, 0, 0.761, 0], movable: true, mass: 0.35}
  - {name: cup1, shape: cylinder, radius: 0.04, length: 0.1, pose: [1.30, 0, 0.751, 0], movable: true, mass: 0.2}
  - {name: cup2, shape: cylinder, radius: 0.04, length: 0.1, pose: [1.21, 0, 0.751, 0], movable: true, mass: 0.2}
surfaces:
  - {name: table_top, object: table}
locations:
  - {name: start, base: [-1.5, 0, 0]}
task:
  domain: ../../pddl/mobile_manipulator/domain.pddl
  goal: "(holding can)"
durations: {grasp: 2.0, release: 1.5}
