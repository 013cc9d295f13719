# The robot in a closed room of fixed walls, the goal outside it: unsolvable,
# and proven so (the floor grid finds no way out). Checks the not-solved
# layout of solution.json and exit code 10.
robot:
  urdf: ../../../examples/robots/mobile_manipulator/mobile_manipulator.urdf
  base: [0, 0, 0]
  arm_root: arm_base_link
  tool: tool_link
  gripper: [left_finger_joint]
workspace: {x: [-4, 4], y: [-4, 4]}
objects:
  - {name: wall_w, shape: box, size: [0.2, 3.0, 1.0], pose: [-1.5, 0, 0.5, 0]}
  - {name: wall_e, shape: box, size: [0.2, 3.0, 1.0], pose: [1.5, 0, 0.5, 0]}
  - {name: wall_s, shape: box, size: [2.78, 0.2, 1.0], pose: [0, -1.4, 0.5, 0]}
  - {name: wall_n, shape: box, size: [2.78, 0.2, 1.0], pose: [0, 1.4, 0.5, 0]}
locations:
  - {name: outside, base: [3, 0, 0]}
task:
  domain: ../../../pddl/mobile_manipulator/domain.pddl
  goal: "(robot-at outside)"
