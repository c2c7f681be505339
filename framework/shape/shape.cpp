#include "framework/shape/shape.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <unordered_map>

#include <Eigen/Geometry>

#include "framework/core/error.h"
#include "framework/render/raster.h"
#include "framework/shape/builtin_shapes.h"
#include "framework/shape/gltf_loader.h"

namespace lp {

namespace {

// Triangles whose projection onto the image plane has no area contribute no pixels; triangles
// with no 3D area at all are dropped.
Mesh drop_degenerate(Mesh m) {
  Mesh out;
  out.positions = std::move(m.positions);
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d e1 = out.positions[t[1]] - out.positions[t[0]];
    const Eigen::Vector3d e2 = out.positions[t[2]] - out.positions[t[0]];
    if (e1.cross(e2).squaredNorm() > 0.0) out.triangles.push_back(t);
  }
  return out;
}

// Edges used by exactly one triangle; empty if any edge is shared by more than two (not a
// simple surface, so the outline does not describe it).
std::vector<std::array<std::uint32_t, 2>> boundary_edges(const Mesh& m) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> uses;
  for (const auto& t : m.triangles) {
    for (int k = 0; k < 3; ++k) {
      std::uint32_t a = t[k], b = t[(k + 1) % 3];
      if (a > b) std::swap(a, b);
      ++uses[{a, b}];
    }
  }
  std::vector<std::array<std::uint32_t, 2>> edges;
  for (const auto& [e, n] : uses) {
    if (n > 2) return {};
    if (n == 1) edges.push_back({e.first, e.second});
  }
  return edges;
}

// The boundary as one closed loop of vertex indices if it is a single convex loop, else empty.
std::vector<std::uint32_t> convex_loop(const Mesh& m, const std::vector<std::array<std::uint32_t, 2>>& edges) {
  std::unordered_map<std::uint32_t, std::vector<std::uint32_t>> next;
  for (const auto& e : edges) {
    next[e[0]].push_back(e[1]);
    next[e[1]].push_back(e[0]);
  }
  for (const auto& [v, ns] : next)
    if (ns.size() != 2) return {};
  std::vector<std::uint32_t> loop = {edges[0][0]};
  std::uint32_t prev = edges[0][0], cur = edges[0][1];
  while (cur != loop[0]) {
    if (loop.size() > edges.size()) return {};
    loop.push_back(cur);
    const auto& ns = next[cur];
    const std::uint32_t nxt = ns[0] == prev ? ns[1] : ns[0];
    prev = cur;
    cur = nxt;
  }
  if (loop.size() != edges.size()) return {};  // several loops: holes or islands
  double sign = 0.0;
  const std::size_t n = loop.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d& a = m.positions[loop[i]];
    const Eigen::Vector3d& b = m.positions[loop[(i + 1) % n]];
    const Eigen::Vector3d& c = m.positions[loop[(i + 2) % n]];
    const double cross = (b.x() - a.x()) * (c.y() - b.y()) - (b.y() - a.y()) * (c.x() - b.x());
    if (std::fabs(cross) < 1e-15) continue;
    if (sign == 0.0) sign = cross;
    if (cross * sign < 0.0) return {};
  }
  return loop;
}

// The outline shortcut is only taken where it provably gives the triangles' pixels: the mesh
// is flat, and on a set of test placements the even-odd outline fill and the union of the
// triangles agree on every pixel (overlapping flat triangles, which even-odd would punch holes
// into, fail this test).
bool outline_matches_triangles(const Shape& shape) {
  const int size = 160;
  const Instance placements[] = {
      {80.0, 80.0, 150.0, {0.0, 0.0, 0.0}, 0, {1, 1, 1}},
      {80.3, 79.6, 131.7, {0.0, 0.0, 37.0}, 0, {1, 1, 1}},
      {81.1, 80.9, 143.9, {41.0, 23.0, 113.0}, 0, {1, 1, 1}},
      {79.5, 80.2, 97.3, {-63.0, 71.0, -12.5}, 0, {1, 1, 1}},
  };
  RasterScratch s;
  std::vector<std::uint8_t> a(size * size), b(size * size);
  for (const auto& inst : placements) {
    std::fill(a.begin(), a.end(), 0);
    std::fill(b.begin(), b.end(), 0);
    rasterize_instance(shape, inst, size, size, s, [&](int y, int x0, int x1) {
      for (int x = x0; x < x1; ++x) a[y * size + x] ^= 1;  // xor: overlapping outline spans would show
    });
    rasterize_triangles(shape, inst, size, size, s, [&](int y, int x0, int x1) {
      for (int x = x0; x < x1; ++x) b[y * size + x] = 1;
    });
    if (a != b) return false;
  }
  return true;
}

}  // namespace

namespace {

std::shared_ptr<Shape> build_shape(const std::string& spec, Mesh raw) {
  Mesh m = drop_degenerate(std::move(raw));
  if (m.triangles.empty()) fail_input(spec, "has no triangle of non-zero size");
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = Eigen::Vector3d::Constant(-1e300);
  for (const auto& t : m.triangles)
    for (auto i : t) {
      lo = lo.cwiseMin(m.positions[i]);
      hi = hi.cwiseMax(m.positions[i]);
    }
  if (!lo.allFinite() || !hi.allFinite()) fail_input(spec, "has vertex positions that are not finite");
  const double side = (hi - lo).maxCoeff();
  if (!(side > 0.0)) fail_input(spec, "has no extent");
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  for (auto& p : m.positions) p = (p - centre) / side;

  auto shape = std::make_shared<Shape>();
  shape->spec = spec;
  shape->mesh = std::move(m);
  const bool flat = (hi.z() - lo.z()) <= 1e-9 * side;
  if (flat) {
    shape->outline = boundary_edges(shape->mesh);
    if (!shape->outline.empty()) shape->convex_loop = convex_loop(shape->mesh, shape->outline);
    if (!shape->outline.empty() && !outline_matches_triangles(*shape)) {
      shape->outline.clear();
      shape->convex_loop.clear();
    }
  }
  return shape;
}

}  // namespace

ShapePtr make_shape(const std::string& spec, Mesh raw) { return build_shape(spec, std::move(raw)); }

ShapePtr load_shape(const std::string& spec) {
  if (spec.rfind("builtin:", 0) == 0) {
    const std::string name = spec.substr(8);
    if (!is_builtin_shape(name)) fail_input(spec, "unknown built-in shape (expected one of: " + builtin_shape_list() + ")");
    return make_shape(spec, builtin_shape_mesh(name));
  }
  GltfMesh g = load_gltf(spec);
  auto shape = build_shape(spec, std::move(g.mesh));
  shape->warnings = std::move(g.warnings);
  return shape;
}

ShapeSet load_shapes(const std::vector<std::string>& specs) {
  ShapeSet set;
  std::unordered_map<std::string, ShapePtr> seen;
  for (const auto& s : specs) {
    auto it = seen.find(s);
    if (it == seen.end()) it = seen.emplace(s, load_shape(s)).first;
    set.push_back(it->second);
  }
  return set;
}

}  // namespace lp
