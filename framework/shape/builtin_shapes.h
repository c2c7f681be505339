#pragma once
// Shapes that need no file: the paper's Figure 4 triangle, square and circle, and a leaf.
// Each is a flat polygon in the model's XY plane (+y up), fan-triangulated from an interior point.
#include <string>

#include "framework/shape/mesh.h"

namespace lp {

bool is_builtin_shape(const std::string& name);
std::string builtin_shape_list();  // "triangle, square, circle, leaf"
// The raw (not yet centred or unit-sized) mesh; `name` must satisfy is_builtin_shape.
Mesh builtin_shape_mesh(const std::string& name);

inline constexpr int kCircleSegments = 96;  // area deficit of the 96-gon: 0.07%

}  // namespace lp
