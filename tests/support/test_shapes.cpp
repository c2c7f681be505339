#include "tests/support/test_shapes.h"

#include <cmath>
#include <numbers>

#include "framework/render/shape_loader.h"

namespace lp::test {

namespace {

ShapePtr star() {
  Mesh m;
  m.positions.push_back({0, 0, 0});
  for (int k = 0; k < 10; ++k) {
    const double a = k * std::numbers::pi / 5, r = k % 2 ? 0.4 : 1.0;
    m.positions.push_back({r * std::cos(a), r * std::sin(a), 0});
  }
  for (std::uint32_t k = 0; k < 10; ++k) m.triangles.push_back({0, 1 + k, 1 + (k + 1) % 10});
  return make_shape("test:star", m);
}

ShapePtr annulus() {
  Mesh m;
  const int n = 12;
  for (int k = 0; k < n; ++k) {
    const double a = 2 * std::numbers::pi * k / n;
    m.positions.push_back({std::cos(a), std::sin(a), 0});
    m.positions.push_back({0.5 * std::cos(a), 0.5 * std::sin(a), 0});
  }
  for (std::uint32_t k = 0; k < static_cast<std::uint32_t>(n); ++k) {
    const std::uint32_t o0 = 2 * k, i0 = 2 * k + 1, o1 = 2 * ((k + 1) % n), i1 = o1 + 1;
    m.triangles.push_back({o0, o1, i0});
    m.triangles.push_back({i0, o1, i1});
  }
  return make_shape("test:annulus", m);
}

ShapePtr overlapping_quads() {
  Mesh m;
  m.positions = {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}, {1, 1, 0}, {3, 1, 0}, {3, 3, 0}, {1, 3, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}, {4, 5, 6}, {4, 6, 7}};
  return make_shape("test:overlap", m);
}

ShapePtr tetrahedron() {
  Mesh m;
  m.positions = {{1, 1, 1}, {1, -1, -1}, {-1, 1, -1}, {-1, -1, 1}};
  m.triangles = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};
  return make_shape("test:tetrahedron", m);
}

}  // namespace

ShapeSet every_fill_path_shapes() {
  ShapeSet s = load_shapes({"builtin:triangle", "builtin:square", "builtin:circle", "builtin:leaf"});
  s.push_back(star());
  s.push_back(annulus());
  s.push_back(overlapping_quads());
  s.push_back(tetrahedron());
  return s;
}

}  // namespace lp::test
