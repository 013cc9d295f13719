#include <cmath>
#include <string>

#include "ctamp/geometry/shapes.hpp"

namespace ctamp::geometry {

namespace {
void require_positive(double v, const char* what) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    throw GeometryError(std::string("shape ") + what + " must be positive and finite, got " + std::to_string(v));
  }
}
}  // namespace

Shape Shape::box(double x, double y, double z) {
  require_positive(x, "box size x");
  require_positive(y, "box size y");
  require_positive(z, "box size z");
  Shape s;
  s.type = Type::kBox;
  s.box_size = {x, y, z};
  return s;
}

Shape Shape::cylinder(double radius, double length) {
  require_positive(radius, "cylinder radius");
  require_positive(length, "cylinder length");
  Shape s;
  s.type = Type::kCylinder;
  s.radius = radius;
  s.length = length;
  return s;
}

Shape Shape::sphere(double radius) {
  require_positive(radius, "sphere radius");
  Shape s;
  s.type = Type::kSphere;
  s.radius = radius;
  return s;
}

Shape Shape::from_mesh(std::shared_ptr<const Mesh> mesh) {
  if (!mesh || mesh->triangles.empty()) throw GeometryError("mesh shape without triangles");
  Shape s;
  s.type = Type::kMesh;
  s.mesh = std::move(mesh);
  return s;
}

Eigen::Vector3d Shape::half_extents() const {
  switch (type) {
    case Type::kBox: return box_size / 2.0;
    case Type::kCylinder: return {radius, radius, length / 2.0};
    case Type::kSphere: return {radius, radius, radius};
    case Type::kMesh: {
      Eigen::Vector3d m = Eigen::Vector3d::Zero();
      for (const auto& v : mesh->vertices) m = m.cwiseMax(v.cwiseAbs());
      return m;
    }
  }
  return Eigen::Vector3d::Zero();
}

double Shape::bounding_radius() const {
  switch (type) {
    case Type::kBox: return (box_size / 2.0).norm();
    case Type::kCylinder: return std::hypot(radius, length / 2.0);
    case Type::kSphere: return radius;
    case Type::kMesh: {
      double r = 0.0;
      for (const auto& v : mesh->vertices) r = std::max(r, v.norm());
      return r;
    }
  }
  return 0.0;
}

}  // namespace ctamp::geometry
