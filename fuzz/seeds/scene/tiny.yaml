# resolved against the fuzz folder: robot.urdf, box.obj, domain.pddl
robot:
  urdf: robot.urdf
  package_paths: [pkg]
  base: [0, 0, 0]
  arm: {arm_joint: 0.2}
  arm_root: base_link
  tool: tool_link
  gripper: [finger_joint]
  disabled_collisions: [[base_link, arm_link]]
  velocity_limits: {arm_joint: 0.5}
  base_velocity: {linear: 0.5, angular: 1.0}
workspace: {x: [-2, 2], y: [-2, 2]}
objects:
  - {name: table, shape: box, size: [1, 0.6, 0.7], pose: [1, 0, 0.35, 0]}
  - {name: can, shape: cylinder, radius: 0.03, length: 0.12, pose: {xyz: [1, 0, 0.76], rpy: [0, 0, 0]}, movable: true, graspable: true, mass: 0.3}
  - {name: ball, shape: sphere, radius: 0.1, pose: [-1, 1, 0.1, 0], movable: true, mass: 1}
  - {name: crate, shape: mesh, file: meshes/box.obj, scale: [0.3, 0.3, 0.3], pose: [-1, -1, 0.15, 0.5]}
surfaces:
  - {name: table_top, object: table}
  - {name: shelf, region: {x: [0, 1], y: [1, 2]}, z: 0.5}
locations:
  - {name: start, base: [0, 0, 0]}
  - {name: near_table, region: {x: [0.2, 0.4], y: [-0.2, 0.2]}}
task: {domain: domain.pddl, goal: "(robot-at near_table)"}
durations: {grasp: 2.0, release: 1.5}
