# The cup of open_table.yaml's contingency is really there: the executor sees
# it and takes the branch that moves it aside, without replanning.
faults:
  - {type: new_movable, at: 0.0, name: cup, shape: cylinder, radius: 0.04, length: 0.1, pose: [1.19, 0, 0.751, 0], mass: 0.2}
