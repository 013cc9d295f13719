#pragma once
/// The collision world: static and movable objects in separate FCL broadphase
/// managers (dynamic AABB trees), a robot given as a set of bodies rigidly
/// attached to its links, objects attached to a link and carried, and the
/// queries motion planning needs (validity, touched movables, obstacles met
/// along a path in order, clearance).
///
/// Not thread-safe: one world per planning thread (copy it).

#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "ctamp/geometry/fingerprint.hpp"
#include "ctamp/geometry/shapes.hpp"

namespace ctamp::geometry {

/// One collision body of the robot: a shape fixed to link `link` at `origin`
/// (the pose of the shape in the link frame).
struct RobotBody {
  int link = 0;
  Shape shape;
  Isometry origin = Isometry::Identity();
  std::string name;  ///< for messages, e.g. "arm_link_3/collision[0]"
};

/// A robot part in contact with an object of the world: a link's body, or
/// an object the robot carries (`link` -1).
struct RobotContact {
  int link = -1;
  std::string carried;  ///< the carried object, when link is -1
  std::string object;
};

/// Which objects a query considers.
enum class CheckMode {
  kStaticOnly,  ///< walls, tables...: the lazy query of the paper ignores movables
  kAll,         ///< static and movable objects
};

/// A movable object met along a path: its name and the path parameter in [0, 1]
/// of the first contact.
struct PathContact {
  std::string object;
  double s = 0.0;
};

/// Counters, for benchmarks and the solver's statistics.
struct CollisionStats {
  std::uint64_t robot_checks = 0;  ///< whole-robot configuration checks
  std::uint64_t pair_tests = 0;    ///< narrow-phase shape pair tests
};

class CollisionWorld {
 public:
  CollisionWorld();
  ~CollisionWorld();
  CollisionWorld(const CollisionWorld& other);
  CollisionWorld& operator=(const CollisionWorld& other);
  CollisionWorld(CollisionWorld&&) noexcept;
  CollisionWorld& operator=(CollisionWorld&&) noexcept;

  // ---- objects ----
  /// Adds an object; names are unique (std::invalid_argument otherwise).
  void add_object(const std::string& name, const Shape& shape, const Isometry& pose, bool movable);
  void remove_object(const std::string& name);
  bool has_object(const std::string& name) const;
  void set_pose(const std::string& name, const Isometry& pose);
  Isometry pose(const std::string& name) const;
  /// The object's shape (in its own frame).
  const Shape& shape(const std::string& name) const;
  bool is_movable(const std::string& name) const;
  /// Names of all objects, static first, in insertion order.
  std::vector<std::string> object_names() const;

  // ---- the robot ----
  /// Declares the robot's collision bodies; `num_links` sizes the link-pose vectors the queries take.
  void set_robot(std::vector<RobotBody> bodies, int num_links);
  /// Link pairs never checked against each other (adjacent links, pairs the user
  /// disables); an object carried on one is still checked against the other
  /// unless attach() names it a touch link.
  void disable_self_collision(int link_a, int link_b);
  /// Link pairs whose bodies never meet (robot::RobotModel::never_colliding_links):
  /// their bodies are not checked against each other, but an object carried on
  /// one of them still is against the other.
  void skip_body_pair(int link_a, int link_b);
  const std::vector<RobotBody>& robot_bodies() const;

  /// Attaches a movable object to `link`: it keeps its current pose relative to the
  /// link pose in `link_poses`, moves with the link, and is checked like a robot
  /// body (but not against `link` itself, nor the `touch_links`, e.g. the fingers).
  void attach(const std::string& object, int link, const std::vector<Isometry>& link_poses,
              const std::vector<int>& touch_links = {});
  /// Detaches the object, leaving it where `link_poses` put it.
  void detach(const std::string& object, const std::vector<Isometry>& link_poses);
  /// The attached objects' names.
  std::vector<std::string> attached() const;
  /// The link `name` is attached to (-1: none) and its pose in that link's frame.
  std::pair<int, Isometry> attachment(const std::string& name) const;
  /// Adds every object (name, shape, pose, movable, where it is attached) to
  /// `f`: equal worlds (the robot aside) give equal fingerprints.
  void fingerprint(Fingerprint& f) const;
  /// One fingerprint per object (its name, shape, pose or attachment, touch
  /// links), in the world's order: one world's objects a subset of another's
  /// says that the other only has more in it.
  std::vector<std::uint64_t> object_prints() const;

  // ---- queries (link_poses: world pose of every robot link, from forward kinematics) ----
  /// True if the robot (and what it carries) collides with the objects of `mode`.
  bool robot_in_collision(const std::vector<Isometry>& link_poses, CheckMode mode) const;
  /// True if two robot bodies (or a body and a carried object) collide, except disabled pairs.
  bool robot_self_collision(const std::vector<Isometry>& link_poses) const;
  /// The pairs of robot links (index pairs, smaller first, sorted) whose bodies
  /// collide, except disabled pairs: what robot_self_collision found, named.
  std::vector<std::pair<int, int>> self_colliding_links(const std::vector<Isometry>& link_poses) const;
  /// robot_in_collision, then (with `check_self`) robot_self_collision, the
  /// robot posed once for both: the validity check of the planners.
  bool robot_collides(const std::vector<Isometry>& link_poses, CheckMode mode, bool check_self) const;
  /// What touches what where the robot (and what it carries) collides with
  /// the objects of `mode`: every robot link (or carried object) and object
  /// pair in contact, links in body order. For messages, not the hot path.
  std::vector<RobotContact> robot_contacts(const std::vector<Isometry>& link_poses, CheckMode mode) const;
  /// Movable objects the robot touches in this configuration, by name, sorted.
  std::vector<std::string> touching_movables(const std::vector<Isometry>& link_poses) const;
  /// Smallest distance between the robot and the objects of `mode` (m); negative or 0 when in contact.
  double clearance(const std::vector<Isometry>& link_poses, CheckMode mode) const;
  /// Per part of the robot (each body, then each carried object): the link it
  /// moves with and its smallest distance to the objects of `mode` (m; 0 where
  /// it touches or penetrates one), into `out`.
  void part_distances(const std::vector<Isometry>& link_poses, CheckMode mode,
                      std::vector<std::pair<int, double>>& out) const;

  /// Walks a path s in [0, 1] at `steps + 1` evenly spaced samples (poses from `at(s, out)`)
  /// and returns the movable objects hit, in the order the path meets them,
  /// each with the parameter of its first contact.
  std::vector<PathContact> movables_along_path(const std::function<void(double, std::vector<Isometry>&)>& at,
                                               int steps) const;

  /// Distance between two objects of the world (m), 0 when touching.
  double object_distance(const std::string& a, const std::string& b) const;
  /// Smallest distance (m) between the bodies of robot links `a` and `b`, 0
  /// when they touch; infinity when either has no body.
  double link_distance(const std::vector<Isometry>& link_poses, int a, int b) const;
  /// Objects of the world in contact with the named one.
  std::vector<std::string> objects_touching(const std::string& name) const;

  const CollisionStats& stats() const;
  void reset_stats();

 private:
  // robot_self_collision with the robot as last posed; with `pairs`, every
  // colliding pair of links into it (carried objects not checked).
  bool self_collision_posed(std::vector<std::pair<int, int>>* pairs = nullptr) const;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace ctamp::geometry
