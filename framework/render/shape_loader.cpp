#include "framework/render/shape_loader.h"

#include <algorithm>
#include <unordered_map>

#include "framework/core/error.h"
#include "framework/render/raster.h"
#include "framework/shape/assimp_loader.h"
#include "framework/shape/builtin_shapes.h"
#include "framework/shape/gltf_loader.h"
#include "framework/shape/outline.h"

namespace lp {

namespace {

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

std::shared_ptr<Shape> build_shape(const std::string& spec, Mesh raw) {
  UnitMesh m = unit_mesh(spec, std::move(raw));
  auto shape = std::make_shared<Shape>();
  shape->spec = spec;
  shape->mesh = std::move(m.mesh);
  if (m.flat) {
    shape->outline = boundary_edges(shape->mesh);
    if (!shape->outline.empty()) shape->convex_loop = convex_loop(shape->mesh, shape->outline);
    if (!shape->outline.empty() && !outline_matches_triangles(*shape)) {
      shape->outline.clear();
      shape->convex_loop.clear();
    }
    std::vector<char> on_loop(shape->mesh.positions.size(), 0);
    for (std::uint32_t v : shape->convex_loop) on_loop[v] = 1;
    if (!shape->convex_loop.empty())
      for (std::uint32_t v = 0; v < on_loop.size(); ++v)
        if (!on_loop[v]) shape->off_loop.push_back(v);
  }
  return shape;
}

}  // namespace

ShapePtr make_shape(const std::string& spec, Mesh raw) { return build_shape(spec, std::move(raw)); }

ShapePtr load_shape(const std::string& spec) {
  if (spec.rfind("builtin:", 0) == 0) {
    const std::string name = spec.substr(8);
    if (!is_builtin_shape(name))
      fail_input(spec, "unknown built-in shape (expected one of: " + builtin_shape_list() + ")");
    return make_shape(spec, builtin_shape_mesh(name));
  }
  // By extension, the one place that decides: anything not read through assimp is glTF's to
  // refuse or read, as before (its message says what a .gltf or .glb must hold).
  if (is_assimp_shape(spec)) {
    AssimpMesh a = load_assimp(spec);
    auto shape = build_shape(spec, std::move(a.mesh));
    shape->warnings = std::move(a.warnings);
    return shape;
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
