#pragma once
// An elemental shape ready to rasterize: its mesh centred at the bounding-box centre and scaled
// so the largest bounding-box side is 1 (so instance scale means on-screen pixels for every
// shape), plus its outline when the outline alone fills it exactly.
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
  std::vector<std::string> warnings;
};

using ShapePtr = std::shared_ptr<const Shape>;
using ShapeSet = std::vector<ShapePtr>;

// Centres, unit-sizes and analyses a raw mesh. Fails with InputError naming `spec` if it has no
// triangle of non-zero size.
ShapePtr make_shape(const std::string& spec, Mesh raw);

// Loads one resolved spec (builtin or .gltf/.glb path).
ShapePtr load_shape(const std::string& resolved_spec);
// Loads all of a pattern's shapes, each once.
ShapeSet load_shapes(const std::vector<std::string>& resolved_specs);

}  // namespace lp
