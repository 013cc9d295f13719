#pragma once
/// The robot: an immutable kinematic model loaded from URDF (Pinocchio's
/// Model/Data split: RobotModel is shared read-only, KinematicsData is the
/// mutable per-thread workspace), forward kinematics and planning groups.
/// No urdfdom or assimp type appears here.
///
/// Units: metres, radians, seconds; velocity limits in m/s or rad/s, effort in N or N m.

#include <Eigen/Geometry>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "ctamp/geometry/collision_world.hpp"
#include "ctamp/geometry/shapes.hpp"

namespace ctamp::robot {

using geometry::Isometry;

class ReachabilityMap;  // reachability.hpp
struct PlanningGroups;

/// Thrown when a URDF cannot be loaded: the message names the file and the
/// element (link, joint, mesh) that is wrong.
class RobotModelError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A joint. Active joints own `nq` consecutive entries of the configuration
/// vector starting at `q_index`: revolute, continuous, prismatic 1; planar 3
/// (x, y, yaw in the joint frame's xy plane); floating 6 (x, y, z, roll, pitch, yaw).
/// Fixed and mimic joints own none.
struct Joint {
  enum class Type { kFixed, kRevolute, kContinuous, kPrismatic, kPlanar, kFloating };
  std::string name;
  Type type = Type::kFixed;
  int parent_link = -1;
  int child_link = -1;
  Isometry origin = Isometry::Identity();  ///< child joint frame in the parent link frame
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  int q_index = -1;
  int nq = 0;
  /// Per configuration entry: position limits (lower > upper never), velocity and effort limits.
  std::vector<double> lower, upper, max_velocity, max_effort;
  int mimic_of = -1;  ///< joint index this one mimics, or -1
  double mimic_multiplier = 1.0, mimic_offset = 0.0;
};

/// A link and its collision geometry (each `<collision>` element, shape pose in the link frame).
struct Link {
  std::string name;
  int parent_joint = -1;  ///< -1 for the root
  std::vector<std::pair<geometry::Shape, Isometry>> collisions;
  double mass = 0.0;
};

/// Options of the URDF loader.
struct UrdfOptions {
  /// Folders searched for package://NAME/... (the package folder is SEARCH/NAME);
  /// relative mesh paths and package:// paths are also tried relative to the URDF file.
  std::vector<std::string> package_paths;
  /// Add a planar joint "virtual_base" above the root link when the URDF has
  /// neither a planar nor a floating joint, so the base can be planned.
  bool add_virtual_base = true;
};

class RobotModel;

/// How a model's never-colliding link pairs were found: proven now, or read
/// from the cache folder ($CTAMP_CACHE_DIR, else $XDG_CACHE_HOME/ctamp, else
/// ~/.cache/ctamp; CTAMP_CACHE_DIR set empty turns the cache off), where each
/// model's pairs are kept under a fingerprint of its links, bodies, joints
/// and limits, so an edited URDF or mesh is proven again.
struct SelfCollisionProof {
  std::size_t pairs = 0;   ///< pairs proven never to collide
  double seconds = 0.0;    ///< wall-clock time of the proof, or of reading the cache
  bool from_cache = false;
  std::string cache_file;  ///< where the pairs are kept; empty: no cache
};

/// Mutable workspace for kinematics: one per thread.
struct KinematicsData {
  std::vector<Isometry> link_poses;  ///< world pose of every link, after forward_kinematics
  std::vector<double> joint_values;  ///< value of each 1-dof joint (mimics resolved), scratch
};

/// The immutable robot model.
class RobotModel {
 public:
  /// Loads a URDF file. Throws RobotModelError (file, element, reason).
  static std::shared_ptr<const RobotModel> load_urdf(const std::string& path, const UrdfOptions& options = {});
  /// Loads a URDF from text; `base_dir` resolves relative mesh paths.
  static std::shared_ptr<const RobotModel> load_urdf_string(const std::string& xml, const std::string& base_dir,
                                                            const UrdfOptions& options = {},
                                                            const std::string& source_name = "<string>");

  /// This model with one more link, `name`, without geometry, on a fixed joint
  /// at `origin` in `parent_link`'s frame: a frame the URDF lacks, such as a
  /// tool frame with the axes the planner expects. Throws RobotModelError when
  /// `parent_link` is not a link or `name` is taken.
  std::shared_ptr<const RobotModel> with_frame(const std::string& name, const std::string& parent_link,
                                               const Isometry& origin) const;

  const std::string& name() const { return name_; }
  int num_links() const { return static_cast<int>(links_.size()); }
  int num_joints() const { return static_cast<int>(joints_.size()); }
  /// Size of the configuration vector.
  int nq() const { return nq_; }
  const std::vector<Link>& links() const { return links_; }
  const std::vector<Joint>& joints() const { return joints_; }
  int link_index(const std::string& name) const;   ///< -1 if absent
  int joint_index(const std::string& name) const;  ///< -1 if absent
  /// Joints in an order where every parent link is posed before its children.
  const std::vector<int>& joint_order() const { return joint_order_; }

  /// A configuration with every joint at 0 clamped into its limits.
  Eigen::VectorXd neutral() const;
  /// Lower and upper limits of every configuration entry (continuous: +-pi; planar/floating
  /// translations: +-inf unless bounded by the scene).
  Eigen::VectorXd lower_limits() const;
  Eigen::VectorXd upper_limits() const;
  /// Velocity limit of every configuration entry (inf where the URDF gives none).
  Eigen::VectorXd velocity_limits() const;
  bool within_limits(const Eigen::VectorXd& q, double tolerance = 1e-9) const;

  /// Collision bodies of every link, for geometry::CollisionWorld::set_robot.
  std::vector<geometry::RobotBody> collision_bodies() const;
  /// Pairs of links never checked for self collision: those joined by a joint,
  /// and any two welded together by fixed joints (their relative pose never changes).
  std::vector<std::pair<int, int>> adjacent_links() const;
  /// Pairs of links proven never to collide within the joint limits: those with
  /// one or two degrees of freedom between them whose smallest distance over a
  /// grid of those joints exceeds how far any point can move between grid
  /// points. Self collision need not test them (the pairs MoveIt's setup
  /// assistant finds by sampling, here proven). Computed once per model, on
  /// first use; pairs with more freedom, or that come within 1 mm, are kept.
  /// Only the links' own bodies are proven apart, not what they carry.
  /// The proof is cached on disk per model (see SelfCollisionProof).
  std::vector<std::pair<int, int>> never_colliding_links() const;
  /// How never_colliding_links() was found (runs the proof if not yet run).
  SelfCollisionProof self_collision_proof() const;
  /// Sets `world`'s self-collision exemptions for this robot: adjacent_links()
  /// disabled, never_colliding_links() skipped between the links' own bodies.
  void exempt_self_collision(geometry::CollisionWorld& world) const;

  /// Sizes `data` for this model.
  KinematicsData make_data() const;

 private:
  friend class UrdfLoader;
  RobotModel() = default;
  std::string name_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::vector<int> joint_order_;
  int root_link_ = 0;
  int nq_ = 0;
  struct SelfCollisionCache;
  void prove_never_colliding() const;
  // Shared by copies (they are the same model); filled on first use.
  std::shared_ptr<SelfCollisionCache> self_collision_ = make_self_collision_cache();
  static std::shared_ptr<SelfCollisionCache> make_self_collision_cache();
  struct ReachabilityCache;  // reachability.cpp
  std::shared_ptr<ReachabilityCache> reachability_ = make_reachability_cache();
  static std::shared_ptr<ReachabilityCache> make_reachability_cache();
  friend std::shared_ptr<const ReachabilityMap> reachability_map(const RobotModel&, const PlanningGroups&,
                                                                  const Eigen::VectorXd&);
};

/// World pose of every link for configuration `q` (size model.nq()), into data.link_poses.
/// Throws std::invalid_argument naming both sizes when q has the wrong size.
void forward_kinematics(const RobotModel& model, const Eigen::VectorXd& q, KinematicsData& data);

/// Updates only the child links of `chain` (joint indices, parents before children),
/// from the poses already in data: the rest of a forward_kinematics for a
/// configuration that differs from the last one only in those joints (IK moves
/// only the arm's chain). data must come from a forward_kinematics call.
void forward_kinematics_chain(const RobotModel& model, const Eigen::VectorXd& q, const std::vector<int>& chain,
                              KinematicsData& data);

/// The parts of the robot that the planners move.
struct PlanningGroups {
  int base_joint = -1;             ///< a planar joint (x, y, yaw)
  std::vector<int> arm_joints;     ///< the arm's active 1-dof joints, root to tip
  int tool_link = -1;              ///< the arm's tool frame (link)
  std::vector<int> gripper_joints; ///< finger joints (mimics follow)
  std::vector<double> gripper_open, gripper_closed;  ///< finger positions
  /// The farthest the tool got from the arm's root link over 2000 random arm
  /// configurations (m), set by make_groups; 0 = unknown. A truer reach than
  /// the chain bound, which adds every offset as if all were aligned.
  double sampled_reach = 0.0;
};

/// Builds the groups: the base is the planar joint (real or virtual); the arm is the
/// chain of active joints from `arm_root_link` down to `tool_link`. Throws
/// RobotModelError naming the link that is missing or not on a chain.
PlanningGroups make_groups(const RobotModel& model, const std::string& arm_root_link, const std::string& tool_link,
                           const std::vector<std::string>& gripper_joints = {});

/// The links that may touch what the gripper holds, read from the kinematic
/// tree (not from names): below the arm's last joint, each gripper joint's
/// (and each joint mimicking one's) parent link (the palm the fingers hang on)
/// and child subtree (the fingers and their pads, knuckles and tips), and the
/// tool link. A hand without gripper joints: the tool link and the link it is
/// welded on (the hand). A carried object is checked against every other
/// link, the wrist and links welded to it (a camera) included.
std::vector<int> touch_links(const RobotModel& model, const PlanningGroups& groups);

/// Indices into q of the arm joints, in group order.
std::vector<int> arm_q_indices(const RobotModel& model, const PlanningGroups& groups);

}  // namespace ctamp::robot
