#pragma once
// An elemental shape ready to rasterize: its mesh centred at the bounding-box centre and scaled
// so the largest bounding-box side is 1 (so instance scale means on-screen pixels for every
// shape), plus its outline when the outline alone fills it exactly. Made by make_shape and
// load_shapes (render/shape_loader.h): whether the outline fills it exactly is checked with the
// rasterizer, a layer above this one.
#include <array>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "framework/shape/mesh.h"

namespace lp {

struct Shape {
  std::string spec;  // as resolved: "builtin:circle" or an absolute path
  Mesh mesh;         // centred, unit-sized
  // Boundary edges (vertex index pairs). Set when the mesh is flat and its triangles tile it
  // without overlap: then even-odd filling of the outline covers exactly the pixels the
  // triangles cover, with far fewer edge-row steps. Empty otherwise (triangles are filled).
  std::vector<std::array<std::uint32_t, 2>> outline;
  // The outline as one loop of vertex indices, when it is convex (every built-in shape): then a
  // scanline crosses exactly two of its edges, found by walking the two chains from the top
  // vertex down, without collecting and sorting crossings.
  std::vector<std::uint32_t> convex_loop;
  // With a convex loop, the mesh's other vertices (a fan's centre): the shape's bounds count them.
  std::vector<std::uint32_t> off_loop;
  std::vector<std::string> warnings;
};

using ShapePtr = std::shared_ptr<const Shape>;
using ShapeSet = std::vector<ShapePtr>;

// A raw mesh with its triangles of no 3D area dropped, centred and unit-sized; flat: no extent in
// z (relative to its size), so its outline may stand for it. InputError naming `spec` if no
// triangle has non-zero size, a position is not finite or it has no extent.
struct UnitMesh {
  Mesh mesh;
  bool flat = false;
};
UnitMesh unit_mesh(const std::string& spec, Mesh raw);

}  // namespace lp
