#pragma once
// Internal to src/viewer: a top-down SVG of a scene (x right, y up; metres to
// pixels) with a title, a legend, a scale bar, and labels placed where they
// overlap no earlier label (each tries spots round its anchor, nearest first).
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "ctamp/io/scene.hpp"

namespace ctamp::viewer::detail {

struct Box {
  double x0, y0, x1, y1;
  bool overlaps(const Box& o) const { return x0 < o.x1 && o.x0 < x1 && y0 < o.y1 && o.y0 < y1; }
};

class SvgCanvas {
 public:
  static constexpr double kMinWidth = 800;    // px of the map: readable at the default scale
  static constexpr double kLegendWidth = 230;  // px beside the map
  static constexpr double kTitleHeight = 34;   // px above it
  static constexpr double kFont = 12;          // px of a label

  explicit SvgCanvas(const io::Scene& sc)
      : sc_(sc), scale_(std::max(60.0, kMinWidth / (sc.x_max - sc.x_min))) {}

  double X(double x) const { return (x - sc_.x_min) * scale_; }
  double Y(double y) const { return kTitleHeight + (sc_.y_max - y) * scale_; }
  double scale() const { return scale_; }
  double map_width() const { return (sc_.x_max - sc_.x_min) * scale_; }
  double map_height() const { return (sc_.y_max - sc_.y_min) * scale_; }
  std::ostringstream& out() { return body_; }

  /// An object's footprint at `pose`: circles for cylinders and spheres, else its box turned by the yaw.
  void footprint(const io::SceneObject& o, const geometry::Isometry& pose, const std::string& style) {
    const Eigen::Vector3d c = pose.translation(), he = o.shape.half_extents();
    using T = geometry::Shape::Type;
    if (o.shape.type == T::kCylinder || o.shape.type == T::kSphere) {
      body_ << "<circle cx='" << X(c.x()) << "' cy='" << Y(c.y()) << "' r='" << o.shape.radius * scale_ << "' " << style
            << "><title>" << o.name << "</title></circle>\n";
      return;
    }
    rect(c.x(), c.y(), he.x(), he.y(), yaw(pose), style, o.name);
  }

  void rect(double x, double y, double hx, double hy, double yaw_rad, const std::string& style, const std::string& title) {
    body_ << "<rect x='" << -hx * scale_ << "' y='" << -hy * scale_ << "' width='" << 2 * hx * scale_ << "' height='"
          << 2 * hy * scale_ << "' " << style << " transform='translate(" << X(x) << "," << Y(y) << ") rotate("
          << -yaw_rad * 180.0 / M_PI << ")'><title>" << title << "</title></rect>\n";
  }

  /// A label near (x, y) (metres), in the first of a ring of spots that
  /// overlaps no label placed before; the anchor is joined to it by a thin line
  /// when moved off it.
  void label(double x, double y, const std::string& text, const std::string& colour) {
    const double w = 0.6 * kFont * static_cast<double>(text.size()) + 4, h = kFont + 3;
    const double ax = X(x), ay = Y(y);
    Box best{ax + 4, ay - h - 2, ax + 4 + w, ay - 2};
    bool found = false;
    for (int ring = 0; ring < 8 && !found; ++ring) {
      for (int k = 0; k < 8 && !found; ++k) {
        const double a = 2 * M_PI * k / 8 + 0.4 * ring, r = ring == 0 ? 6 : 6 + 14 * ring;
        const double cx = ax + r * std::cos(a), cy = ay - r * std::sin(a);
        const Box b{cx - (std::cos(a) < -0.3 ? w : 0), cy - h / 2, cx + (std::cos(a) < -0.3 ? 0 : w), cy + h / 2};
        if (inside(b) && std::none_of(labels_.begin(), labels_.end(), [&](const Box& o) { return o.overlaps(b); })) {
          best = b, found = true;
        }
      }
    }
    labels_.push_back(best);
    if (found && std::hypot((best.x0 + best.x1) / 2 - ax, (best.y0 + best.y1) / 2 - ay) > 20) {
      body_ << "<line x1='" << ax << "' y1='" << ay << "' x2='" << (best.x0 + best.x1) / 2 << "' y2='" << (best.y0 + best.y1) / 2
            << "' stroke='" << colour << "' stroke-width='0.7'/>\n";
    }
    body_ << "<text class='label' x='" << best.x0 + 2 << "' y='" << best.y1 - 3 << "' data-w='" << w << "' data-h='" << h
          << "' font-size='" << kFont << "' fill='" << colour << "' stroke='white' stroke-width='3' paint-order='stroke'>"
          << escape(text) << "</text>\n";
  }

  /// The whole picture: title, the map drawn so far, scale bar and legend.
  std::string finish(const std::string& title, const std::vector<std::pair<std::string, std::string>>& legend) const {
    const double w = map_width() + kLegendWidth, h = std::max(kTitleHeight + map_height(), kTitleHeight + 40 + 22.0 * legend.size());
    std::ostringstream o;
    o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << w << "' height='" << h << "' viewBox='0 0 " << w << " " << h
      << "' font-family='sans-serif'>\n<rect width='100%' height='100%' fill='white'/>\n"
      << "<text x='8' y='22' font-size='16' font-weight='bold'>" << escape(title) << "</text>\n"
      << "<rect x='0' y='" << kTitleHeight << "' width='" << map_width() << "' height='" << map_height()
      << "' fill='#fbfbfb' stroke='black'/>\n"
      << body_.str() << scale_bar();
    double y = kTitleHeight + 16;
    const double x = map_width() + 12;
    o << "<text x='" << x << "' y='" << y << "' font-size='13' font-weight='bold'>Legend</text>\n";
    for (const auto& [swatch, text] : legend) {
      y += 22;
      o << "<g transform='translate(" << x << "," << y - 12 << ")'>" << swatch << "</g><text x='" << x + 34 << "' y='" << y
        << "' font-size='12'>" << escape(text) << "</text>\n";
    }
    o << "</svg>\n";
    return o.str();
  }

  static double yaw(const geometry::Isometry& p) { return std::atan2(p.linear()(1, 0), p.linear()(0, 0)); }
  static std::string escape(const std::string& s) {
    std::string o;
    for (char c : s) o += c == '<' ? "&lt;" : c == '>' ? "&gt;" : c == '&' ? "&amp;" : std::string(1, c);
    return o;
  }

 private:
  bool inside(const Box& b) const { return b.x0 >= 0 && b.x1 <= map_width() && b.y0 >= kTitleHeight && b.y1 <= kTitleHeight + map_height(); }

  // 1, 2 or 5 m, whichever is nearest 120 px, bottom left.
  std::string scale_bar() const {
    double metres = 1;
    for (double m : {1.0, 2.0, 5.0}) if (std::abs(m * scale_ - 120) < std::abs(metres * scale_ - 120)) metres = m;
    const double x = 12, y = kTitleHeight + map_height() - 14, len = metres * scale_;
    std::ostringstream o;
    o << "<g stroke='black' stroke-width='2'><line x1='" << x << "' y1='" << y << "' x2='" << x + len << "' y2='" << y
      << "'/><line x1='" << x << "' y1='" << y - 5 << "' x2='" << x << "' y2='" << y + 5 << "'/><line x1='" << x + len
      << "' y1='" << y - 5 << "' x2='" << x + len << "' y2='" << y + 5 << "'/></g><text x='" << x + len / 2 - 10 << "' y='"
      << y - 8 << "' font-size='12'>" << metres << " m</text>\n";
    return o.str();
  }

  const io::Scene& sc_;
  double scale_;
  std::ostringstream body_;
  std::vector<Box> labels_;
};

}  // namespace ctamp::viewer::detail
