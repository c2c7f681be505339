#pragma once
// The exact binary rasterizer. A pixel (x, y) is covered when its centre (x + 0.5, y + 0.5) is
// inside; on an edge, left and top are inside, right and bottom are not. Every edge's crossing of
// a scanline is computed by edge_x() from the edge's endpoints ordered by y, so two triangles that
// share an edge compute the same crossing bit for bit: no cracks, no double coverage.
//
// Instances are drawn as spans: span(y, x0, x1) for x in [x0, x1) of row y, already clipped to
// the image. Spans of one instance may overlap when its triangles do (a 3D model seen from the
// front covers the same pixel with front and back faces), so consumers take the union.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include <Eigen/Core>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "framework/pattern/pattern.h"
#include "framework/shape/shape.h"

namespace lp {

struct RasterScratch {
  std::vector<Eigen::Vector2d> screen;  // projected vertices of the current instance
  std::vector<Eigen::Vector2d> loop;    // the convex loop's points among them, in loop order
  std::vector<double> crossings;        // rows x capacity
  std::vector<std::uint16_t> counts;    // crossings per row
  int capacity = 8;
};

// The 2x3 map from unit-model space to the screen: rotate (x, then y, then z axis), scale,
// project orthographically along the model's z axis, flip y (model +y is screen up).
struct InstanceTransform {
  Eigen::Matrix<double, 2, 3> linear;
  Eigen::Vector2d offset;
};
InstanceTransform instance_transform(const Instance& inst);
// The instance's 3D rotation Rz(rz) Ry(ry) Rx(rx), angles in degrees.
Eigen::Matrix3d instance_rotation(const Instance& inst);

// Screen-space bounding box of a projected shape, in pixel rows/columns it may touch.
struct PixelBounds {
  int x0, y0, x1, y1;  // half-open
  bool empty() const { return x0 >= x1 || y0 >= y1; }
};

namespace raster_detail {

// The crossing of edge (a, b), a.y < b.y, with the scanline y = yc.
inline double edge_x(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double yc) {
  return a.x() + (yc - a.y()) * ((b.x() - a.x()) / (b.y() - a.y()));
}
// First row whose centre is at or below y (rows r with r + 0.5 >= y).
// ceil for |v| < 2^31, exact, without a libm call (baseline x86-64 has no rounding instruction).
// Clamped first so far-off vertices cannot overflow an int; NaN clamps to the low end.
inline int ceil_to_int(double v) {
  v = v > -1e9 ? (v < 1e9 ? v : 1e9) : -1e9;
  const int t = static_cast<int>(v);  // truncates toward zero
  return t + (static_cast<double>(t) < v);
}
inline int first_row(double y) { return ceil_to_int(y - 0.5); }
inline int first_col(double x) { return ceil_to_int(x - 0.5); }

template <class SpanFn>
inline void emit(int y, double xa, double xb, int width, SpanFn& span) {
#if defined(__SSE2__)
  // first_col of both ends at once, the same operations lane by lane: clamp (NaN to the low
  // end, as ceil_to_int), truncate, add 1 where the truncation is below the value.
  __m128d v = _mm_sub_pd(_mm_set_pd(xb, xa), _mm_set1_pd(0.5));
  v = _mm_min_pd(_mm_max_pd(v, _mm_set1_pd(-1e9)), _mm_set1_pd(1e9));
  const __m128i t = _mm_cvttpd_epi32(v);
  const __m128i below = _mm_shuffle_epi32(_mm_castpd_si128(_mm_cmplt_pd(_mm_cvtepi32_pd(t), v)), 0x08);
  const __m128i c = _mm_sub_epi32(t, below);
  int x0 = _mm_cvtsi128_si32(c), x1 = _mm_cvtsi128_si32(_mm_shuffle_epi32(c, 1));
#else
  int x0 = first_col(xa), x1 = first_col(xb);
#endif
  x0 = std::max(x0, 0);
  x1 = std::min(x1, width);
  if (x1 > x0) span(y, x0, x1);
}

// Fills one triangle: interval(row, xa, xb) with xa <= xb for every scanline (row + 0.5) it
// crosses, rows clipped to [0, height).
template <class IntervalFn>
inline void fill_triangle(Eigen::Vector2d v0, Eigen::Vector2d v1, Eigen::Vector2d v2, int height,
                          IntervalFn& interval) {
  if (v1.y() < v0.y()) std::swap(v0, v1);
  if (v2.y() < v1.y()) std::swap(v1, v2);
  if (v1.y() < v0.y()) std::swap(v0, v1);
  if (!(v2.y() > v0.y())) return;  // flat or NaN
  const int r_begin = std::max(first_row(v0.y()), 0);
  const int r_mid = std::clamp(first_row(v1.y()), r_begin, std::max(height, r_begin));
  const int r_end = std::min(first_row(v2.y()), height);
  for (int r = r_begin; r < std::min(r_mid, r_end); ++r) {
    const double yc = r + 0.5;
    const double xl = edge_x(v0, v2, yc), xs = edge_x(v0, v1, yc);
    interval(r, std::min(xl, xs), std::max(xl, xs));
  }
  for (int r = std::max(r_mid, r_begin); r < r_end; ++r) {
    const double yc = r + 0.5;
    const double xl = edge_x(v0, v2, yc), xs = edge_x(v1, v2, yc);
    interval(r, std::min(xl, xs), std::max(xl, xs));
  }
}

// Even-odd fill of a closed set of edges within rows [y0, y1): interval(row, xa, xb) for each
// inside run, in increasing x. Returns false (and emits nothing) if a row has more crossings than
// the scratch holds; the caller retries, the scratch having grown.
template <class IntervalFn>
inline bool fill_outline(const Eigen::Vector2d* pts, const std::vector<std::array<std::uint32_t, 2>>& edges, int y0,
                         int y1, RasterScratch& s, IntervalFn& interval) {
  const int rows = y1 - y0;
  const int cap = s.capacity;
  if (s.counts.size() < static_cast<std::size_t>(rows)) s.counts.resize(rows);
  if (s.crossings.size() < static_cast<std::size_t>(rows) * cap)
    s.crossings.resize(static_cast<std::size_t>(rows) * cap);
  std::fill(s.counts.begin(), s.counts.begin() + rows, 0);
  int most = 0;
  for (const auto& e : edges) {
    Eigen::Vector2d a = pts[e[0]], b = pts[e[1]];
    if (a.y() == b.y()) continue;
    if (a.y() > b.y()) std::swap(a, b);
    const int rb = std::max(first_row(a.y()), y0), re = std::min(first_row(b.y()), y1);
    const double slope = (b.x() - a.x()) / (b.y() - a.y());  // the same operations as edge_x
    for (int r = rb; r < re; ++r) {
      const int slot = s.counts[r - y0]++;
      if (slot < cap) s.crossings[static_cast<std::size_t>(r - y0) * cap + slot] = a.x() + ((r + 0.5) - a.y()) * slope;
      most = std::max(most, slot + 1);
    }
  }
  if (most > cap) {
    s.capacity = most;
    return false;
  }
  for (int r = 0; r < rows; ++r) {
    const int n = s.counts[r];
    double* xs = s.crossings.data() + static_cast<std::size_t>(r) * cap;
    if (n == 2) {
      interval(r + y0, std::min(xs[0], xs[1]), std::max(xs[0], xs[1]));
      continue;
    }
    for (int i = 1; i < n; ++i) {  // insertion sort: rows hold a handful of crossings
      const double v = xs[i];
      int j = i - 1;
      while (j >= 0 && xs[j] > v) {
        xs[j + 1] = xs[j];
        --j;
      }
      xs[j + 1] = v;
    }
    for (int i = 0; i + 1 < n; i += 2) interval(r + y0, xs[i], xs[i + 1]);
  }
  return true;
}

// A convex loop's projected points in loop order (contiguous: the chains below walk them without
// an index), with its first topmost and first bottommost point.
struct LoopPoints {
  const Eigen::Vector2d* p;
  int n, top, bottom;
};

// Fills a convex polygon: each scanline between the top and the bottom vertex crosses one edge of
// each chain. Crossings use the same operations as edge_x, so the pixels equal those of
// fill_outline and of the triangles.
template <class IntervalFn>
inline void fill_convex(const LoopPoints& loop, int y0, int y1, IntervalFn& interval) {
  const Eigen::Vector2d* const p = loop.p;
  const int n = loop.n, top = loop.top;
  const double ytop = p[top].y(), ybottom = p[loop.bottom].y();
  if (!(ybottom > ytop)) return;
  const int rb = std::max(first_row(ytop), y0), re = std::min(first_row(ybottom), y1);
  if (rb >= re) return;
  // Chain f walks forward from the top vertex, chain g backward; each holds its current edge (a, b)
  // with a above b, and advances while the scanline is at or below b.
  int fa = top, fb = (top + 1) % n, ga = top, gb = (top + n - 1) % n;
  double fslope = 0.0, gslope = 0.0;
  bool fnew = true, gnew = true;
  for (int r = rb; r < re; ++r) {
    const double yc = r + 0.5;
    while (p[fb].y() <= yc) {
      fa = fb;
      fb = fb + 1 == n ? 0 : fb + 1;
      fnew = true;
    }
    while (p[gb].y() <= yc) {
      ga = gb;
      gb = gb == 0 ? n - 1 : gb - 1;
      gnew = true;
    }
    const Eigen::Vector2d &a1 = p[fa], &b1 = p[fb], &a2 = p[ga], &b2 = p[gb];
    if (fnew) {
      fslope = (b1.x() - a1.x()) / (b1.y() - a1.y());
      fnew = false;
    }
    if (gnew) {
      gslope = (b2.x() - a2.x()) / (b2.y() - a2.y());
      gnew = false;
    }
    const double x1 = a1.x() + (yc - a1.y()) * fslope, x2 = a2.x() + (yc - a2.y()) * gslope;
    interval(r, std::min(x1, x2), std::max(x1, x2));
  }
}

// A loop of n contiguous points with its first topmost and first bottommost point found.
inline LoopPoints loop_points(const Eigen::Vector2d* p, int n) {
  int top = 0, bottom = 0;
  double ytop = n > 0 ? p[0].y() : 0.0, ybottom = ytop;
  for (int i = 1; i < n; ++i) {
    const double y = p[i].y();
    if (y < ytop) ytop = y, top = i;
    if (y > ybottom) ybottom = y, bottom = i;
  }
  return {p, n, top, bottom};
}

// The projected points of the shape's convex loop, in loop order, into s.loop.
inline LoopPoints gather_loop(const Shape& shape, const Eigen::Vector2d* pts, RasterScratch& s) {
  const std::uint32_t* const index = shape.convex_loop.data();
  const int n = static_cast<int>(shape.convex_loop.size());
  s.loop.resize(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) s.loop[static_cast<std::size_t>(i)] = pts[index[i]];
  return loop_points(s.loop.data(), n);
}

// Scanline intervals of the projected instance `pts`, rows [y0, y1) of a target `height`
// rows tall: the outline when the shape has one, else every triangle.
template <class IntervalFn>
inline void fill_instance(const Shape& shape, const Eigen::Vector2d* pts, int y0, int y1, int height, RasterScratch& s,
                          IntervalFn& interval) {
  if (!shape.convex_loop.empty()) {
    fill_convex(gather_loop(shape, pts, s), y0, y1, interval);
    return;
  }
  if (!shape.outline.empty()) {
    while (!fill_outline(pts, shape.outline, y0, y1, s, interval)) {
    }
    return;
  }
  for (const auto& t : shape.mesh.triangles) fill_triangle(pts[t[0]], pts[t[1]], pts[t[2]], height, interval);
}

}  // namespace raster_detail

// Projects `shape` placed by `inst` into `out` (one point per mesh vertex) and returns the pixel
// bounds clipped to the image of width x height. With y_subsamples = S the y coordinates are
// multiplied by S, so scanline r + 0.5 of the result is sub-scanline (r + 0.5) / S of the image
// and the bounds' rows are sub-rows in [0, S * height).
PixelBounds project_points(const Shape& shape, const Instance& inst, int width, int height, Eigen::Vector2d* out,
                           int y_subsamples = 1);
inline PixelBounds project_instance(const Shape& shape, const Instance& inst, int width, int height, RasterScratch& s) {
  s.screen.resize(shape.mesh.positions.size());
  return project_points(shape, inst, width, height, s.screen.data());
}
// For a shape with a convex loop: its loop's points projected straight into s.loop, in loop
// order, and the other vertices for the bounds; the points and bounds of project_instance() and
// gather_loop(), without projecting into s.screen and gathering.
PixelBounds project_loop(const Shape& shape, const Instance& inst, int width, int height, RasterScratch& s,
                         raster_detail::LoopPoints& loop);

// Sets bytes [0, n) of p to v, n >= 1, inline: a memset call per span would make the rasterizer
// spill its registers around every call. Overlapping stores cover the ends.
inline void fill_span_bytes(std::uint8_t* p, int n, std::uint8_t v) {
  const std::uint64_t v8 = 0x0101010101010101ull * v;
  const std::uint32_t v4 = static_cast<std::uint32_t>(v8);
  if (n >= 8) {
    int i = 0;
    for (; i + 16 <= n; i += 16) {
      std::memcpy(p + i, &v8, 8);
      std::memcpy(p + i + 8, &v8, 8);
    }
    if (i + 8 <= n) {
      std::memcpy(p + i, &v8, 8);
      i += 8;
    }
    if (i < n) std::memcpy(p + n - 8, &v8, 8);
  } else if (n >= 4) {
    std::memcpy(p, &v4, 4);
    std::memcpy(p + n - 4, &v4, 4);
  } else {
    p[0] = v;
    p[n - 1] = v;
    p[n >> 1] = v;
  }
}

// Rasterizes one instance: span(y, x0, x1) for every covered run of pixels.
template <class SpanFn>
void rasterize_instance(const Shape& shape, const Instance& inst, int width, int height, RasterScratch& s,
                        SpanFn&& span) {
  const PixelBounds b = project_instance(shape, inst, width, height, s);
  if (b.empty()) return;
  auto to_pixels = [&](int y, double xa, double xb) { raster_detail::emit(y, xa, xb, width, span); };
  raster_detail::fill_instance(shape, s.screen.data(), b.y0, b.y1, height, s, to_pixels);
}

// Rasterizes every triangle of the instance separately (no outline shortcut); tests compare the two.
template <class SpanFn>
void rasterize_triangles(const Shape& shape, const Instance& inst, int width, int height, RasterScratch& s,
                         SpanFn&& span) {
  const PixelBounds b = project_instance(shape, inst, width, height, s);
  if (b.empty()) return;
  auto to_pixels = [&](int y, double xa, double xb) { raster_detail::emit(y, xa, xb, width, span); };
  for (const auto& t : shape.mesh.triangles)
    raster_detail::fill_triangle(s.screen[t[0]], s.screen[t[1]], s.screen[t[2]], height, to_pixels);
}

}  // namespace lp
