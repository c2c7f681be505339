#include "strategies/local_search/guide_start.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "framework/core/rng.h"
#include "framework/image/error_diffusion.h"
#include "framework/render/raster.h"

namespace lp {

namespace {

// Mean guide over each c x c cell of the frame (the last row and column clipped), row-major.
std::vector<double> guide_cell_means(const Image& guide, double c, int columns, int rows) {
  std::vector<double> sum(static_cast<std::size_t>(columns) * rows, 0.0), count(sum.size(), 0.0);
  for (int y = 0; y < guide.height; ++y) {
    const int cy = std::min(rows - 1, static_cast<int>((y + 0.5) / c));
    const float* row = guide.row(y);
    for (int x = 0; x < guide.width; ++x) {
      const std::size_t i = static_cast<std::size_t>(cy) * columns +
                            static_cast<std::size_t>(std::min(columns - 1, static_cast<int>((x + 0.5) / c)));
      sum[i] += std::clamp(static_cast<double>(row[static_cast<std::size_t>(x) * guide.channels]), 0.0, 1.0);
      count[i] += 1.0;
    }
  }
  for (std::size_t i = 0; i < sum.size(); ++i) sum[i] = count[i] > 0 ? sum[i] / count[i] : 0.0;
  return sum;
}

// Instances per cell, error-diffused from `demand` (instances a cell asks for), serpentine rows.
std::vector<int> guide_cell_counts(const std::vector<double>& demand, int columns, int rows) {
  std::vector<int> out(demand.size(), 0);
  serpentine_diffuse<double>(
      columns, rows, [&](std::size_t p) { return demand[p]; },
      [&](std::size_t p, double v) {
        out[p] = std::max(0, static_cast<int>(std::floor(v + 0.5)));
        return static_cast<double>(out[p]);
      });
  return out;
}

}  // namespace

double mean_shape_area(const ShapeSet& shapes) {
  constexpr int kSide = 64;
  double total = 0.0;
  RasterScratch scratch;
  for (const ShapePtr& shape : shapes) {
    Instance in;
    in.x = in.y = kSide / 2.0;
    in.scale = kSide;
    std::int64_t covered = 0;
    rasterize_instance(*shape, in, kSide, kSide, scratch, [&](int, int x0, int x1) { covered += x1 - x0; });
    total += static_cast<double>(covered) / (kSide * kSide);
  }
  return shapes.empty() ? 1.0 : std::max(total / static_cast<double>(shapes.size()), 1e-3);
}

Pattern guide_start(const Pattern& frame, const Image& guide, const ShapeSet& shapes, const GuideStartSettings& s,
                    std::uint64_t seed) {
  Pattern p = frame;
  p.instances.clear();
  const double area = mean_shape_area(shapes) * s.scale * s.scale;
  const double c = std::max(1.0, std::sqrt(area));  // one instance's area a cell
  const int columns = std::max(1, static_cast<int>(std::ceil(frame.width / c)));
  const int rows = std::max(1, static_cast<int>(std::ceil(frame.height / c)));
  std::vector<double> demand = guide_cell_means(guide, c, columns, rows);
  double total = 0.0;
  const double w = frame.width, h = frame.height;
  for (int cy = 0; cy < rows; ++cy)
    for (int cx = 0; cx < columns; ++cx) {
      // A clipped cell holds less area: its demand shrinks with it.
      const double cell = (std::min(w, (cx + 1) * c) - cx * c) * (std::min(h, (cy + 1) * c) - cy * c);
      double& d = demand[static_cast<std::size_t>(cy) * columns + cx];
      d *= cell / area;
      total += d;
    }
  if (total > s.max_instances)
    for (double& d : demand) d *= s.max_instances / total;
  const std::vector<int> counts = guide_cell_counts(demand, columns, rows);
  Stream rng(seed, 0, 0, Purpose::InitialPattern);
  const auto shape_count = static_cast<std::uint32_t>(std::max<std::size_t>(1, shapes.size()));
  for (std::size_t i = 0; i < counts.size(); ++i)
    for (int k = 0; k < counts[i] && static_cast<int>(p.instances.size()) < s.max_instances; ++k) {
      const double x0 = static_cast<double>(i % static_cast<std::size_t>(columns)) * c;
      const double y0 = static_cast<double>(i / static_cast<std::size_t>(columns)) * c;
      Instance in;
      in.x = std::min(rng.uniform(x0, x0 + c), static_cast<double>(frame.width));
      in.y = std::min(rng.uniform(y0, y0 + c), static_cast<double>(frame.height));
      in.scale = s.scale;
      in.rotation = {0.0, 0.0, rng.uniform(-180.0, 180.0)};
      in.shape = static_cast<int>(rng.below(shape_count));
      p.instances.push_back(in);
    }
  relax_guide_start(p, guide, shapes, s.relax);
  if (p.has_ids)
    for (std::size_t i = 0; i < p.instances.size(); ++i) p.instances[i].id = static_cast<std::uint64_t>(i);
  return p;
}

}  // namespace lp
