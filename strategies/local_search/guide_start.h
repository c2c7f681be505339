#pragma once
// local_search's start from the guide ("start": "guide"): where the objective blurs, a grey area
// is matched by a density of instances, and reaching one from an empty frame through one-instance
// adds and then thousands of small corrections is most of a run (benchmarks/RESULTS.md,
// 2026-12-24, "local_search starts from the guide"). This places the instances at once: the frame
// cut into cells of about one instance's area, each cell's demand the instances that cover its
// mean grey, diffused over the cells (Floyd-Steinberg, serpentine) so that each area's count
// follows the guide; then guide_relax.h spreads the centres into blue noise and sizes each
// instance to its own cell's grey, because what a sigma-3 blur still sees after that is the grain
// of clumped instances, which the optimizer repairs only move by move (RESULTS.md, 2026-12-24
// evening, "the guide start relaxed": z / z_ht 22-56% lower at 30,000 iterations).
#include <cstdint>

#include "framework/image/image.h"
#include "framework/pattern/pattern.h"
#include "framework/shape/shape.h"
#include "strategies/local_search/guide_relax.h"

namespace lp {

struct GuideStartSettings {
  double scale = 4.5;  // pixels: the size the cells are cut for (s.relax then sizes each instance)
  int max_instances = 5000;
  GuideRelaxSettings relax;
};

// The mean area of `shapes` at scale 1, flat (the fraction of its bounding square a shape
// covers, rasterized at 64 pixels, so any mesh is measured as it renders).
double mean_shape_area(const ShapeSet& shapes);

// The starting pattern on `frame` (its size, shapes and ids kept, its instances replaced) for the
// 1-channel `guide` at the frame's size. Centres jittered within their cells, rotations about z
// and shapes uniform, flat, from Stream(seed, 0, 0, Purpose::InitialPattern) in cell order.
// A cell's grey g asks for g cells' area of instances; a total past max_instances is scaled down
// to it. Then s.relax (guide_relax.h) moves and sizes them.
Pattern guide_start(const Pattern& frame, const Image& guide, const ShapeSet& shapes, const GuideStartSettings& s,
                    std::uint64_t seed);

}  // namespace lp
