# A table with twenty cups round the can (tamp_bench table n=20 seed 1). Loaded
# with base_dir = examples. Before the clearing kept its lazy arm path, cup2 was
# moved three times, each time into the next fresh path, and the budget ran out.
robot:
  urdf: robots/mobile_manipulator/mobile_manipulator.urdf
  base: [-1.2000, 0.0000, 0]
  arm_root: arm_base_link
  tool: tool_link
  gripper: [left_finger_joint]
  base_velocity: {linear: 0.5, angular: 1.0}
  base_acceleration: {linear: 0.5, angular: 1.0}
workspace: {x: [-2.5000, 3.0000], y: [-2.0000, 2.0000]}
objects:
  - {name: table, shape: box, size: [0.8000, 1.2000, 0.7000], pose: [1.5000, 0.0000, 0.3500, 0.0000], movable: false}
  - {name: can, shape: cylinder, radius: 0.0330, length: 0.1200, pose: [1.4702, -0.2238, 0.7610, 0.0000], movable: true, graspable: true, mass: 0.3500}
  - {name: cup0, shape: cylinder, radius: 0.0419, length: 0.1000, pose: [1.7114, -0.3283, 0.7510, 0.0000], movable: true, graspable: true, mass: 0.2000}
  - {name: cup1, shape: cylinder, radius: 0.0357, length: 0.1000, pose: [1.6298, -0.5335, 0.7510, 0.0000], movable: true, graspable: true, mass: 0.2000}
  - {name: cup2, shape: cylinder, radius: 0.0422, length: 0.1000, pose: [1.2060, -0.1998, 0.7510, 0.0000], movable: true, graspable: true, mass: 0.2000}
  - {name: cup3, shape: cylinder, radius: 0.0375, length: 0.1000, pose: [1.1826, -0.4886, 0.7510, 0.0000], movable: true, graspable: true, mass: 0.2000}
  - {name: cup4, shape: cylinder, radius: 0.0362, length: 0.1000, pose: [1.2741, 0.1503, 0.7510, 0.0000], movable: true, graspable: true, mass: 0.2000}
  - {name: cup5, shape: cylinder, radius: 0.0366, length: 0.1000, pose: [1.5237, -0.0029, 0.7510, 0.0000], movable: true, graspable: true, mass: 0.2000}
  - {name: cup6, shape: cylinder, radius: 0.0434, length: 0.1000, pose: [1.7359, -0.2109, 0.7510, 0.0000], movable: true, graspable: true, mass: 0.2000}
  - {name: cup7, shape: cylinder, radius: 0.0425, length: 0.1000, pose: [1.5609, 0.1625, 0.7510, 0.0000], movable: true, graspable: true, mass: 0.2000}
  - {name: cup8, shape: cylinder, radius: 0.0380, length: 0.1000, pose: [1.8145, 0.0045, 0.7510, 0.0000], movable: true, graspable: true, mass: 0.2000}
  - {name: cup9, shape: cylinder, radius: 0.0431, length: 0.1000, pose: [1.3301, -0.0829, 0.7510, 0.0000], movable: true, graspable: true, mass: 0.2000}
  - {name: cup10, shape: cylinder, radius: 0.0376, length: 0.1000, pose: [1.4130, -0.4869, 0.7510, 0.0000], movable: true, graspable: true, mass: 0.2000}
  - {name: cup11, shape: cylinder, radius: 0.0364, length: 0.1000, pose: [1.2890, -0.4008, 0.7510, 0.0000], movable: true, graspable: true, mass: 0.2000}
  - {name: cup12, shape: cylinder, radius: 0.0438, length: 0.1000, pose: [1.2447, 0.0205, 0.7510, 0.0000], movable: true, graspable: true, mass: 0.2000}
  - {name: cup13, shape: cylinder, radius: 0.0376, length: 0.1000, pose: [1.6603, 0.1379, 0.7510, 0.0000], movable: true, graspable: true, mass: 0.2000}
  - {name: cup14, shape: cylinder, radius: 0.0370, length: 0.1000, pose: [1.7513, -0.5197, 0.7510, 0.0000], movable: true, graspable: true, mass: 0.2000}
  - {name: cup15, shape: cylinder, radius: 0.0408, length: 0.1000, pose: [1.6439, 0.0194, 0.7510, 0.0000], movable: true, graspable: true, mass: 0.2000}
  - {name: cup16, shape: cylinder, radius: 0.0392, length: 0.1000, pose: [1.6351, -0.2536, 0.7510, 0.0000], movable: true, graspable: true, mass: 0.2000}
  - {name: cup17, shape: cylinder, radius: 0.0355, length: 0.1000, pose: [1.3726, 0.1554, 0.7510, 0.0000], movable: true, graspable: true, mass: 0.2000}
  - {name: cup18, shape: cylinder, radius: 0.0365, length: 0.1000, pose: [1.3885, 0.0176, 0.7510, 0.0000], movable: true, graspable: true, mass: 0.2000}
  - {name: cup19, shape: cylinder, radius: 0.0373, length: 0.1000, pose: [1.5026, -0.3842, 0.7510, 0.0000], movable: true, graspable: true, mass: 0.2000}
surfaces:
  - {name: table_top, object: table}
locations:
  - {name: start, base: [-1.2000, 0.0000, 0]}
task: {domain: ../pddl/mobile_manipulator/domain.pddl, goal: "(holding can)"}
durations: {grasp: 2.0, release: 1.5}
