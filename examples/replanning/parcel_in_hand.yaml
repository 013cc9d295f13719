# Realises the contemplated event of namo_contingencies.yaml: the parcel is in the
# gripper when the arm first starts to move.
faults:
  - {type: gripper_not_empty, at: 0.0, object: {name: parcel, shape: box, size: [0.08, 0.3, 0.55], mass: 1.0}}
