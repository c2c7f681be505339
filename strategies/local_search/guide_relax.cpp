#include "strategies/local_search/guide_relax.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "framework/objective/mean_abs_difference.h"
#include "framework/render/raster.h"
#include "strategies/local_search/guide_start.h"

namespace lp {

namespace {

// Instances bucketed by centre on a square grid, for the nearest-centre search of each pixel.
class RelaxCentreGrid {
 public:
  RelaxCentreGrid(const Pattern& p, double cell) : cell_(cell) {
    columns_ = std::max(1, static_cast<int>(std::ceil(p.width / cell)));
    rows_ = std::max(1, static_cast<int>(std::ceil(p.height / cell)));
    start_.assign(static_cast<std::size_t>(columns_) * rows_ + 1, 0);
    for (const Instance& in : p.instances) ++start_[bucket(in.x, in.y) + 1];
    for (std::size_t b = 1; b < start_.size(); ++b) start_[b] += start_[b - 1];
    std::vector<int> fill(start_.begin(), start_.end() - 1);
    members_.resize(p.instances.size());
    for (std::size_t i = 0; i < p.instances.size(); ++i)
      members_[static_cast<std::size_t>(fill[bucket(p.instances[i].x, p.instances[i].y)]++)] = static_cast<int>(i);
  }

  // The instance whose centre is nearest (x, y); the lowest index among equals. -1: none.
  int nearest(const Pattern& p, double x, double y) const {
    const int gx = clamp_to(static_cast<int>(x / cell_), columns_), gy = clamp_to(static_cast<int>(y / cell_), rows_);
    double best = std::numeric_limits<double>::infinity();
    int found = -1;
    for (int r = 0; r <= std::max(columns_, rows_); ++r) {
      // Every bucket of ring r lies at least (r - 1) cells from (x, y).
      const double reach = (r - 1) * cell_;
      if (found >= 0 && reach > 0 && reach * reach >= best) break;
      for (int by = gy - r; by <= gy + r; ++by) {
        if (by < 0 || by >= rows_) continue;
        const bool edge_row = by == gy - r || by == gy + r;
        for (int bx = gx - r; bx <= gx + r; bx += (edge_row || r == 0) ? 1 : 2 * r) {
          if (bx < 0 || bx >= columns_) continue;
          const std::size_t b = static_cast<std::size_t>(by) * columns_ + bx;
          for (int k = start_[b]; k < start_[b + 1]; ++k) {
            const int i = members_[static_cast<std::size_t>(k)];
            const Instance& in = p.instances[static_cast<std::size_t>(i)];
            const double d = (in.x - x) * (in.x - x) + (in.y - y) * (in.y - y);
            if (d < best || (d == best && i < found)) best = d, found = i;
          }
        }
      }
    }
    return found;
  }

 private:
  static int clamp_to(int v, int n) { return std::clamp(v, 0, n - 1); }
  std::size_t bucket(double x, double y) const {
    return static_cast<std::size_t>(clamp_to(static_cast<int>(y / cell_), rows_)) * columns_ +
           static_cast<std::size_t>(clamp_to(static_cast<int>(x / cell_), columns_));
  }
  double cell_;
  int columns_ = 1, rows_ = 1;
  std::vector<int> start_, members_;
};

double relax_guide_at(const Image& guide, int x, int y) {
  return std::clamp(static_cast<double>(guide.row(y)[static_cast<std::size_t>(x) * guide.channels]), 0.0, 1.0);
}

// Each lit pixel's nearest instance, -1 where the guide is black (those pixels weigh nothing).
std::vector<int> relax_owners(const Pattern& p, const Image& guide) {
  const double cell =
      std::max(1.0, std::sqrt(static_cast<double>(p.width) * p.height / std::max<std::size_t>(1, p.instances.size())));
  const RelaxCentreGrid grid(p, cell);
  std::vector<int> owner(static_cast<std::size_t>(p.width) * p.height, -1);
  for (int y = 0; y < p.height; ++y)
    for (int x = 0; x < p.width; ++x)
      if (relax_guide_at(guide, x, y) > 0)
        owner[static_cast<std::size_t>(y) * p.width + x] = grid.nearest(p, x + 0.5, y + 0.5);
  return owner;
}

// One Lloyd sweep: each centre to its cell's centroid weighted by g^2, under which a relaxed
// point set's density follows g (a quantizer's points go as the weight's square root in 2-D).
void relax_lloyd_sweep(Pattern& p, const Image& guide) {
  const std::vector<int> owner = relax_owners(p, guide);
  std::vector<double> sx(p.instances.size(), 0.0), sy(sx.size(), 0.0), sw(sx.size(), 0.0);
  for (int y = 0; y < p.height; ++y)
    for (int x = 0; x < p.width; ++x) {
      const int i = owner[static_cast<std::size_t>(y) * p.width + x];
      if (i < 0) continue;
      const double g = relax_guide_at(guide, x, y), w = g * g;
      sx[static_cast<std::size_t>(i)] += w * (x + 0.5);
      sy[static_cast<std::size_t>(i)] += w * (y + 0.5);
      sw[static_cast<std::size_t>(i)] += w;
    }
  for (std::size_t i = 0; i < p.instances.size(); ++i)
    if (sw[i] > 0) p.instances[i].x = sx[i] / sw[i], p.instances[i].y = sy[i] / sw[i];
}

// Sizes each instance to its cell's guide mass (its area at scale 1 from its shape), then
// corrects by the cover the render gives each cell, which counts its neighbours' overlaps.
void relax_fit_scales(Pattern& p, const Image& guide, const ShapeSet& shapes, const GuideRelaxSettings& s) {
  const std::vector<int> owner = relax_owners(p, guide);
  std::vector<double> mass(p.instances.size(), 0.0);
  for (int y = 0; y < p.height; ++y)
    for (int x = 0; x < p.width; ++x) {
      const int i = owner[static_cast<std::size_t>(y) * p.width + x];
      if (i >= 0) mass[static_cast<std::size_t>(i)] += relax_guide_at(guide, x, y);
    }
  std::vector<double> unit(shapes.size(), 1.0);
  for (std::size_t k = 0; k < shapes.size(); ++k) unit[k] = mean_shape_area({shapes[k]});
  for (std::size_t i = 0; i < p.instances.size(); ++i) {
    Instance& in = p.instances[i];
    const double a = unit.empty() ? 1.0 : unit[static_cast<std::size_t>(in.shape) % unit.size()];
    in.scale = std::clamp(std::sqrt(mass[i] / a), s.scale_min, s.scale_max);
  }
  RasterScratch scratch;
  for (int pass = 0; pass < s.fit_passes; ++pass) {
    const std::vector<std::uint8_t> mask = render_mask(p, shapes, scratch);
    std::vector<double> cover(p.instances.size(), 0.0);
    for (std::size_t q = 0; q < owner.size(); ++q)
      if (owner[q] >= 0 && mask[q]) cover[static_cast<std::size_t>(owner[q])] += 1.0;
    for (std::size_t i = 0; i < p.instances.size(); ++i) {
      const double ratio = std::clamp(mass[i] / std::max(cover[i], 1.0), 0.25, 4.0);
      p.instances[i].scale = std::clamp(p.instances[i].scale * std::sqrt(ratio), s.scale_min, s.scale_max);
    }
  }
}

}  // namespace

void relax_guide_start(Pattern& p, const Image& guide, const ShapeSet& shapes, const GuideRelaxSettings& s) {
  if (p.instances.empty()) return;
  for (int k = 0; k < s.sweeps; ++k) relax_lloyd_sweep(p, guide);
  if (s.fit_passes >= 0) relax_fit_scales(p, guide, shapes, s);
}

}  // namespace lp
