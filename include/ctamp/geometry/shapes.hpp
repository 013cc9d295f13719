#pragma once
/// Collision shapes of ctamp, independent of FCL: boxes, cylinders, spheres and
/// triangle meshes. Lengths in metres, poses as Eigen isometries (world frame
/// unless said otherwise).

#include <Eigen/Geometry>
#include <array>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace ctamp::geometry {

using Isometry = Eigen::Isometry3d;

/// Thrown for bad geometry input: unreadable or empty meshes, negative sizes.
/// The message names the file (or the shape) and what is wrong.
class GeometryError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A triangle mesh in its own frame (metres, after any scale).
struct Mesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
  std::string source;  ///< the file it came from, for messages
};

/// A collision shape. Boxes take full side lengths (like URDF and FCL);
/// cylinders are centred with their axis along z.
struct Shape {
  enum class Type { kBox, kCylinder, kSphere, kMesh };
  Type type = Type::kBox;
  Eigen::Vector3d box_size = Eigen::Vector3d::Zero();  ///< kBox: x, y, z side lengths (m)
  double radius = 0.0;                                 ///< kCylinder, kSphere (m)
  double length = 0.0;                                 ///< kCylinder (m)
  std::shared_ptr<const Mesh> mesh;                    ///< kMesh

  static Shape box(double x, double y, double z);
  static Shape cylinder(double radius, double length);
  static Shape sphere(double radius);
  static Shape from_mesh(std::shared_ptr<const Mesh> mesh);

  /// Radius of a sphere about the shape's origin that contains it (m).
  double bounding_radius() const;
  /// Half extents of the shape's axis-aligned box in its own frame (m).
  Eigen::Vector3d half_extents() const;
};

/// Loads a mesh (STL, OBJ, DAE and whatever assimp reads) as triangles, with
/// node transforms applied and every vertex multiplied by `scale`. Throws
/// GeometryError naming the file when it cannot be read or holds no triangles.
std::shared_ptr<const Mesh> load_mesh(const std::string& path, const Eigen::Vector3d& scale = Eigen::Vector3d::Ones());

}  // namespace ctamp::geometry
