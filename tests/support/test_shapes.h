#pragma once
// Shapes that exercise every fill path of the rasterizer, for tests that must hold on all of
// them: the built-ins (convex loops), a star (a non-convex outline), an annulus (an outline
// with a hole, even-odd), two overlapping quads (flat, filled by triangles, overlapping
// itself) and a tetrahedron (a 3D mesh whose faces overlap on screen).
#include "framework/shape/shape.h"

namespace lp::test {

ShapeSet every_fill_path_shapes();

}  // namespace lp::test
