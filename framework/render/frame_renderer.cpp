#include "framework/render/frame_renderer.h"

#include <algorithm>
#include <cmath>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "framework/render/raster.h"

namespace lp {

namespace {

constexpr int kBandRows = 16;

struct BandScratch {
  RasterScratch raster;
  std::vector<float> cov;  // band rows x instance width
  struct Interval {
    int row;
    double xa, xb;
  };
  std::vector<Interval> intervals;  // triangle-mode shapes: merged per sub-row before use
};

// Adds coverage `weight` * |[xa, xb) ∩ [x, x + 1)| to cov[x - x0] for every pixel x.
inline void add_interval(float* cov, int x0, int x1, double xa, double xb, float weight) {
  xa = std::max(xa, static_cast<double>(x0));
  xb = std::min(xb, static_cast<double>(x1));
  if (!(xb > xa)) return;
  const int ia = static_cast<int>(std::floor(xa)), ib = static_cast<int>(std::floor(xb));
  if (ia == ib) {
    cov[ia - x0] += weight * static_cast<float>(xb - xa);
    return;
  }
  cov[ia - x0] += weight * static_cast<float>(ia + 1 - xa);
  for (int x = ia + 1; x < ib; ++x) cov[x - x0] += weight;
  if (ib < x1) cov[ib - x0] += weight * static_cast<float>(xb - ib);
}

}  // namespace

void FrameRenderer::project_all(const Pattern& pattern, const ShapeSet& shapes, int subsamples) {
  projected_.resize(pattern.instances.size());
  std::size_t total = 0;
  for (std::size_t i = 0; i < pattern.instances.size(); ++i) {
    projected_[i].first_point = static_cast<int>(total);
    total += shapes[pattern.instances[i].shape]->mesh.positions.size();
  }
  points_.resize(total);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, pattern.instances.size(), 64), [&](const auto& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      const Instance& inst = pattern.instances[i];
      Projected& p = projected_[i];
      const PixelBounds b = project_points(*shapes[inst.shape], inst, pattern.width, pattern.height,
                                           points_.data() + p.first_point, subsamples);
      p.x0 = b.x0;
      p.x1 = b.x1;
      p.y0 = b.y0 / subsamples;
      p.y1 = b.empty() ? p.y0 : (b.y1 + subsamples - 1) / subsamples;
      if (b.empty()) p.x1 = p.x0;
    }
  });
}

template <class Composite>
void FrameRenderer::run_bands(const Pattern& pattern, const ShapeSet& shapes, int subsamples, int height,
                              Composite&& composite) {
  project_all(pattern, shapes, subsamples);
  tbb::enumerable_thread_specific<BandScratch> scratch;
  const int bands = (height + kBandRows - 1) / kBandRows;
  const float weight = 1.0f / static_cast<float>(subsamples);
  tbb::parallel_for(0, bands, [&](int band) {
    BandScratch& s = scratch.local();
    const int by0 = band * kBandRows, by1 = std::min(height, by0 + kBandRows);
    for (std::size_t i = 0; i < pattern.instances.size(); ++i) {
      const Projected& p = projected_[i];
      if (p.x1 <= p.x0 || p.y1 <= by0 || p.y0 >= by1) continue;
      const int ry0 = std::max(p.y0, by0), ry1 = std::min(p.y1, by1);
      const int cw = p.x1 - p.x0;
      s.cov.assign(static_cast<std::size_t>(ry1 - ry0) * cw, 0.0f);
      const Shape& shape = *shapes[pattern.instances[i].shape];
      const Eigen::Vector2d* pts = points_.data() + p.first_point;
      if (!shape.outline.empty()) {
        // Outline intervals of one sub-row are disjoint: add them directly.
        auto add = [&](int sub_row, double xa, double xb) {
          add_interval(s.cov.data() + static_cast<std::size_t>(sub_row / subsamples - ry0) * cw, p.x0, p.x1, xa, xb,
                       weight);
        };
        raster_detail::fill_instance(shape, pts, ry0 * subsamples, ry1 * subsamples, height * subsamples, s.raster,
                                     add);
      } else {
        // Triangles overlap (front and back faces): take the union per sub-row first.
        s.intervals.clear();
        auto collect = [&](int sub_row, double xa, double xb) {
          if (sub_row >= ry0 * subsamples && sub_row < ry1 * subsamples) s.intervals.push_back({sub_row, xa, xb});
        };
        raster_detail::fill_instance(shape, pts, ry0 * subsamples, ry1 * subsamples, height * subsamples, s.raster,
                                     collect);
        std::sort(s.intervals.begin(), s.intervals.end(),
                  [](const auto& a, const auto& b) { return a.row != b.row ? a.row < b.row : a.xa < b.xa; });
        for (std::size_t k = 0; k < s.intervals.size();) {
          const int row = s.intervals[k].row;
          double xa = s.intervals[k].xa, xb = s.intervals[k].xb;
          for (++k; k < s.intervals.size() && s.intervals[k].row == row && s.intervals[k].xa <= xb; ++k)
            xb = std::max(xb, s.intervals[k].xb);
          add_interval(s.cov.data() + static_cast<std::size_t>(row / subsamples - ry0) * cw, p.x0, p.x1, xa, xb,
                       weight);
        }
      }
      composite(i, p.x0, p.x1, ry0, ry1, s.cov.data());
    }
  });
}

void FrameRenderer::render(const Pattern& pattern, const ShapeSet& shapes, const FrameStyle& style, Image& out) {
  if (out.width != pattern.width || out.height != pattern.height || out.channels != 3)
    out = Image(pattern.width, pattern.height, 3);
  for (std::size_t i = 0; i < out.pixel_count(); ++i)
    for (int c = 0; c < 3; ++c) out.data[3 * i + c] = style.background[c];
  const int subsamples = std::max(1, style.subsamples);
  run_bands(pattern, shapes, subsamples, pattern.height,
            [&](std::size_t i, int x0, int x1, int y0, int y1, const float* cov) {
              const auto& col = style.use_instance_colors ? pattern.instances[i].color : style.foreground;
              const int cw = x1 - x0;
              for (int y = y0; y < y1; ++y) {
                float* px = out.row(y) + static_cast<std::size_t>(x0) * 3;
                const float* cv = cov + static_cast<std::size_t>(y - y0) * cw;
                if (style.blend == Blend::Over) {
                  for (int x = 0; x < cw; ++x) {
                    const float a = std::min(cv[x], 1.0f) * style.opacity;
                    px[3 * x + 0] += a * (col[0] - px[3 * x + 0]);
                    px[3 * x + 1] += a * (col[1] - px[3 * x + 1]);
                    px[3 * x + 2] += a * (col[2] - px[3 * x + 2]);
                  }
                } else {
                  for (int x = 0; x < cw; ++x) {
                    const float a = std::min(cv[x], 1.0f) * style.opacity;
                    px[3 * x + 0] += a * col[0];
                    px[3 * x + 1] += a * col[1];
                    px[3 * x + 2] += a * col[2];
                  }
                }
              }
            });
}

void FrameRenderer::render_premultiplied(const Pattern& pattern, const ShapeSet& shapes, const FrameStyle& style,
                                         Image& out) {
  if (out.width != pattern.width || out.height != pattern.height || out.channels != 4)
    out = Image(pattern.width, pattern.height, 4);
  std::fill(out.data.begin(), out.data.end(), 0.0f);
  const int subsamples = std::max(1, style.subsamples);
  run_bands(pattern, shapes, subsamples, pattern.height,
            [&](std::size_t i, int x0, int x1, int y0, int y1, const float* cov) {
              const auto& col = style.use_instance_colors ? pattern.instances[i].color : style.foreground;
              const int cw = x1 - x0;
              for (int y = y0; y < y1; ++y) {
                float* px = out.row(y) + static_cast<std::size_t>(x0) * 4;
                const float* cv = cov + static_cast<std::size_t>(y - y0) * cw;
                for (int x = 0; x < cw; ++x) {
                  const float a = std::min(cv[x], 1.0f) * style.opacity;
                  float* p = px + 4 * x;
                  if (style.blend == Blend::Over) {
                    p[0] += a * (col[0] - p[0]);
                    p[1] += a * (col[1] - p[1]);
                    p[2] += a * (col[2] - p[2]);
                    p[3] += a * (1.0f - p[3]);
                  } else {
                    p[0] += a * col[0];
                    p[1] += a * col[1];
                    p[2] += a * col[2];
                    p[3] = std::min(1.0f, p[3] + a);  // alpha is coverage: it saturates where light does not
                  }
                }
              }
            });
}

void FrameRenderer::coverage(const Pattern& pattern, const ShapeSet& shapes, int subsamples, Image& out,
                             float opacity) {
  if (out.width != pattern.width || out.height != pattern.height || out.channels != 1)
    out = Image(pattern.width, pattern.height, 1);
  std::fill(out.data.begin(), out.data.end(), 0.0f);
  run_bands(pattern, shapes, std::max(1, subsamples), pattern.height,
            [&](std::size_t, int x0, int x1, int y0, int y1, const float* cov) {
              const int cw = x1 - x0;
              for (int y = y0; y < y1; ++y) {
                float* px = out.row(y) + x0;
                const float* cv = cov + static_cast<std::size_t>(y - y0) * cw;
                // Union of independent coverages: 1 - (1 - a)(1 - b).
                for (int x = 0; x < cw; ++x) px[x] += std::min(cv[x], 1.0f) * opacity * (1.0f - px[x]);
              }
            });
}

}  // namespace lp
