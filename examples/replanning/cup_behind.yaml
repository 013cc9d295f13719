# The occluding cup of table_contingencies.yaml is really there (the robot's
# model did not have it): the executor takes the "occluded" branch.
faults:
  - {type: new_movable, at: 0.0, name: cup2, shape: cylinder, radius: 0.04, length: 0.1, pose: [1.15, 0, 0.751, 0], mass: 0.2}
