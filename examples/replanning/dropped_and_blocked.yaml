# For examples/namo/long_detour.yaml: the board falls from the gripper soon
# after it is picked, and later a static obstacle appears on the way on.
faults:
  - {type: drop, at: 0.3}
  - {type: new_static, at: 0.6, size: [0.4, 0.4, 0.8]}
