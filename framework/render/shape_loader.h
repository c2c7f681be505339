#pragma once
// Shapes made ready to rasterize: the mesh unit-sized (shape/shape.h) and, for a flat one, its
// outline kept only where the rasterizer's even-odd fill of it gives exactly the triangles'
// pixels. Here, above both, because that check draws with the rasterizer.
#include <string>
#include <vector>

#include "framework/shape/mesh.h"
#include "framework/shape/shape.h"

namespace lp {

// Centres, unit-sizes and analyses a raw mesh. Fails with InputError naming `spec` if it has no
// triangle of non-zero size.
ShapePtr make_shape(const std::string& spec, Mesh raw);

// Loads one resolved spec: builtin, or a path read by its extension (.fbx .obj .dae .ply .stl
// .3ds through assimp, anything else as .gltf/.glb).
ShapePtr load_shape(const std::string& resolved_spec);
// Loads all of a pattern's shapes, each once.
ShapeSet load_shapes(const std::vector<std::string>& resolved_specs);

}  // namespace lp
