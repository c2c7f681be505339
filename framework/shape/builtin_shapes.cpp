#include "framework/shape/builtin_shapes.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

namespace lp {

namespace {

// Fan from the centroid of the outline; valid for the star-shaped outlines built here.
Mesh fan(const std::vector<Eigen::Vector2d>& outline) {
  Mesh m;
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  for (const auto& p : outline) c += p;
  c /= static_cast<double>(outline.size());
  m.positions.emplace_back(c.x(), c.y(), 0.0);
  for (const auto& p : outline) m.positions.emplace_back(p.x(), p.y(), 0.0);
  const auto n = static_cast<std::uint32_t>(outline.size());
  for (std::uint32_t i = 0; i < n; ++i) m.triangles.push_back({0, 1 + i, 1 + (i + 1) % n});
  return m;
}

std::vector<Eigen::Vector2d> leaf_outline() {
  // A pointed ovate leaf along +y: half-width w(t) = 0.36 sin(pi t)^0.75 (1 - 0.35 t), t in [0, 1]
  // from the stalk end to the tip.
  std::vector<Eigen::Vector2d> right, out;
  const int n = 40;
  for (int i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / n;
    const double w = 0.36 * std::pow(std::sin(std::numbers::pi * t), 0.75) * (1.0 - 0.35 * t);
    right.emplace_back(w, t - 0.5);
  }
  for (int i = 0; i <= n; ++i) out.push_back(right[i]);                            // stalk to tip, right side
  for (int i = n - 1; i >= 1; --i) out.emplace_back(-right[i].x(), right[i].y());  // tip to stalk, left side
  return out;
}

}  // namespace

bool is_builtin_shape(const std::string& name) {
  return name == "triangle" || name == "square" || name == "circle" || name == "leaf";
}

std::string builtin_shape_list() { return "builtin:triangle, builtin:square, builtin:circle, builtin:leaf"; }

Mesh builtin_shape_mesh(const std::string& name) {
  if (name == "square") return fan({{-0.5, -0.5}, {0.5, -0.5}, {0.5, 0.5}, {-0.5, 0.5}});
  if (name == "triangle") {
    const double h = std::sqrt(3.0) / 2.0;  // equilateral, pointing up
    Mesh m;
    m.positions = {{-0.5, -h / 2, 0.0}, {0.5, -h / 2, 0.0}, {0.0, h / 2, 0.0}};
    m.triangles = {{0, 1, 2}};
    return m;
  }
  if (name == "circle") {
    std::vector<Eigen::Vector2d> o;
    for (int i = 0; i < kCircleSegments; ++i) {
      const double a = 2.0 * std::numbers::pi * i / kCircleSegments;
      o.emplace_back(0.5 * std::cos(a), 0.5 * std::sin(a));
    }
    return fan(o);
  }
  if (name == "leaf") return fan(leaf_outline());
  throw std::logic_error("builtin_shape_mesh: unknown shape " + name);
}

}  // namespace lp
