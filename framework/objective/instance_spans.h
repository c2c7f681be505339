#pragma once
// The pixels one instance covers, as disjoint spans: what the incremental objectives add to and
// take from their per-pixel counts. The rasterizer's spans of one instance are disjoint already
// when the shape is filled from its outline (even-odd runs, or the convex loop's one run per
// row); a shape filled triangle by triangle may cover a pixel twice (a 3D model's front and back
// faces), so its spans are sorted and merged.
#include <vector>

#include "framework/objective/objective.h"
#include "framework/render/raster.h"
#include "framework/shape/shape.h"

namespace lp {

struct PixelSpan {
  int y, x0, x1;  // row y, columns [x0, x1)
};

// Appends the instance's disjoint spans to `out` and returns their bounds (empty if none).
Footprint append_instance_spans(const Shape& shape, const Instance& inst, int width, int height, RasterScratch& raster,
                                std::vector<PixelSpan>& out);

}  // namespace lp
