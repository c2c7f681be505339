#pragma once
// A pattern as SVG, for plotters, laser-cut gobos and Illustrator: one <path> per instance, in
// pattern order (later instances drawn over earlier ones, as in the render), in pixel units on a
// canvas of the pattern's size (viewBox 0 0 W H, y down like the image). Each path is the
// instance's outline mapped exactly as the rasterizer maps it (instance_transform: rotations,
// scale, orthographic projection), so a shape tilted in 3D is written as its projection, which
// for a flat shape is exact; filled even-odd, as the rasterizer fills outlines, so holes stay
// holes. A shape with no outline (a mesh that is not flat, or whose triangles overlap) has no
// silhouette to write as a path and is refused.
#include <array>
#include <optional>
#include <string>

#include "framework/pattern/pattern.h"
#include "framework/shape/shape.h"

namespace lp {

struct SvgStyle {
  bool use_instance_colors = true;                    // else every path in `foreground`
  std::array<float, 3> foreground{1.0f, 1.0f, 1.0f};  // display values, as configs give them
  std::optional<std::array<float, 3>> background;     // a full-canvas <rect> first, if given
};

// The SVG text. InputError naming `source` and the shape (/shapes/k) when a used shape has no
// outline.
std::string pattern_svg(const Pattern& pattern, const ShapeSet& shapes, const SvgStyle& style,
                        const std::string& source);

}  // namespace lp
