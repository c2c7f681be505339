#pragma once
// A flat mesh's outline, the candidate for the rasterizer's outline shortcut (Shape::outline,
// Shape::convex_loop). Only topology and the plane's geometry: whether the outline's fill really
// gives the triangles' pixels is the rasterizer's to say (render/shape_loader.cpp).
#include <array>
#include <cstdint>
#include <vector>

#include "framework/shape/mesh.h"

namespace lp {

using OutlineEdge = std::array<std::uint32_t, 2>;  // vertex indices

// Edges used by exactly one triangle; empty if any edge is shared by more than two (not a
// simple surface, so the outline does not describe it).
std::vector<OutlineEdge> boundary_edges(const Mesh& m);

// The boundary as one closed loop of vertex indices if it is a single convex loop (in x, y),
// else empty.
std::vector<std::uint32_t> convex_loop(const Mesh& m, const std::vector<OutlineEdge>& edges);

}  // namespace lp
