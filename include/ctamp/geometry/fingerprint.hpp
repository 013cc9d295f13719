#pragma once
/// FNV-1a over the bytes of numbers, names, poses and shapes: the keys of
/// ctamp's caches (the never-colliding link pairs on disk, the motion
/// queries a solve has answered). Equal inputs give equal values; a
/// collision is as unlikely as two random 64-bit numbers meeting. Not for
/// security.

#include <cstdint>
#include <cstdio>
#include <string>

#include "ctamp/geometry/shapes.hpp"

namespace ctamp::geometry {

class Fingerprint {
 public:
  void bytes(const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h_ = (h_ ^ c[i]) * 0x100000001b3ULL;
  }
  void number(double v) { bytes(&v, sizeof v); }
  void number(int v) { bytes(&v, sizeof v); }
  void number(std::uint64_t v) { bytes(&v, sizeof v); }
  void text(const std::string& s) {
    number(static_cast<int>(s.size()));
    bytes(s.data(), s.size());
  }
  void pose(const Isometry& t) {
    for (int i = 0; i < 16; ++i) number(t.matrix().data()[i]);
  }
  template <class Vector>
  void vector(const Vector& v) {
    number(static_cast<int>(v.size()));
    for (Eigen::Index i = 0; i < v.size(); ++i) number(static_cast<double>(v[i]));
  }
  /// Type, sizes and, for a mesh, every vertex and triangle.
  void shape(const Shape& s) {
    number(static_cast<int>(s.type));
    for (int i = 0; i < 3; ++i) number(s.box_size[i]);
    number(s.radius), number(s.length);
    if (!s.mesh) return;
    for (const auto& v : s.mesh->vertices) number(v.x()), number(v.y()), number(v.z());
    for (const auto& t : s.mesh->triangles) number(t[0]), number(t[1]), number(t[2]);
  }
  std::uint64_t value() const { return h_; }
  std::string hex() const {
    char out[17];
    std::snprintf(out, sizeof out, "%016llx", static_cast<unsigned long long>(h_));
    return out;
  }

 private:
  std::uint64_t h_ = 0xcbf29ce484222325ULL;
};

}  // namespace ctamp::geometry
