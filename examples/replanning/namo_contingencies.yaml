# The long-detour room of examples/namo with a contemplated event: when the
# robot is about to pick the board, its gripper may still hold a parcel (someone
# handed it over, or an earlier place failed). The conditional plan has a
# branch for it, planned in advance: put the parcel down beside the robot, then
# go on. The executor takes that branch when it sees the parcel; no replanning.
robot:
  urdf: ../robots/mobile_manipulator/mobile_manipulator.urdf
  base: [-3, 0, 0]
  arm_root: arm_base_link
  tool: tool_link
  gripper: [left_finger_joint]
  base_velocity: {linear: 0.5, angular: 1.0}
  base_acceleration: {linear: 0.5, angular: 1.0}
workspace: {x: [-5, 5], y: [-7.5, 7.5]}
objects:
  - {name: board, shape: box, size: [0.08, 1.1, 0.5], pose: [0, 0, 0.251, 0], movable: true, graspable: true, mass: 1.5}
  - {name: wall_south, shape: box, size: [0.3, 6.90, 1.0], pose: [0, -4.05, 0.5, 0], movable: false}
  - {name: wall_north, shape: box, size: [0.3, 5.90, 1.0], pose: [0, 3.55, 0.5, 0], movable: false}
locations:
  - {name: start, base: [-3, 0, 0]}
  - {name: goal, base: [3, 0, 0]}
task:
  domain: ../../pddl/mobile_manipulator/domain.pddl
  goal: "(robot-at goal)"
durations: {grasp: 2.0, release: 1.5}
contingencies:
  - event: gripper_not_empty
    probability: 0.2
    object: {name: parcel, shape: box, size: [0.08, 0.3, 0.55], mass: 1.0}
