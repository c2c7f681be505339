#include "framework/render/raster.h"

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace lp {

Eigen::Matrix3d instance_rotation(const Instance& inst) {
  // Rz(rz) * Ry(ry) * Rx(rx) written out: one sincos per angle, no quaternion round trip (this
  // runs once per instance per candidate).
  constexpr double deg = std::numbers::pi / 180.0;
  const double sx = std::sin(inst.rotation[0] * deg), cx = std::cos(inst.rotation[0] * deg);
  const double sy = std::sin(inst.rotation[1] * deg), cy = std::cos(inst.rotation[1] * deg);
  const double sz = std::sin(inst.rotation[2] * deg), cz = std::cos(inst.rotation[2] * deg);
  Eigen::Matrix3d r;
  r << cz * cy, cz * sy * sx - sz * cx, cz * sy * cx + sz * sx,  //
      sz * cy, sz * sy * sx + cz * cx, sz * sy * cx - cz * sx,   //
      -sy, cy * sx, cy * cx;
  return r;
}

InstanceTransform instance_transform(const Instance& inst) {
  const Eigen::Matrix3d r = instance_rotation(inst);
  InstanceTransform t;
  t.linear.row(0) = inst.scale * r.row(0);
  t.linear.row(1) = -inst.scale * r.row(1);
  t.offset = {inst.x, inst.y};
  return t;
}

namespace {

// Points of one instance: `t.linear * p + t.offset`, with the running bounds of those projected.
struct Projector {
#if defined(__SSE2__)
  explicit Projector(const InstanceTransform& t) {
    c0_ = _mm_loadu_pd(t.linear.col(0).data()), c1_ = _mm_loadu_pd(t.linear.col(1).data());
    c2_ = _mm_loadu_pd(t.linear.col(2).data()), off_ = _mm_loadu_pd(t.offset.data());
  }
#else
  explicit Projector(const InstanceTransform& t) : t_(t) {}
#endif
  // Both coordinates at once, in the association of Eigen's product, ((c0 x + c1 y) + c2 z) +
  // offset, so the point is `t.linear * p + t.offset` bit for bit; min and max keep the bound
  // where a point is NaN, as std::min and std::max do.
  void project(const Eigen::Vector3d& q, Eigen::Vector2d& out) {
#if defined(__SSE2__)
    __m128d v = _mm_mul_pd(c0_, _mm_set1_pd(q[0]));
    v = _mm_add_pd(_mm_mul_pd(c1_, _mm_set1_pd(q[1])), v);
    v = _mm_add_pd(_mm_mul_pd(c2_, _mm_set1_pd(q[2])), v);
    v = _mm_add_pd(v, off_);
    _mm_storeu_pd(out.data(), v);
    lo_ = _mm_min_pd(v, lo_);
    hi_ = _mm_max_pd(v, hi_);
#else
    out = t_.linear * q + t_.offset;
    xmin_ = std::min(xmin_, out.x()), xmax_ = std::max(xmax_, out.x());
    ymin_ = std::min(ymin_, out.y()), ymax_ = std::max(ymax_, out.y());
#endif
  }
  // The pixel bounds of the points projected, clipped to width x height.
  PixelBounds bounds(int width, int height) const {
#if defined(__SSE2__)
    const double xmin = _mm_cvtsd_f64(lo_), ymin = _mm_cvtsd_f64(_mm_unpackhi_pd(lo_, lo_));
    const double xmax = _mm_cvtsd_f64(hi_), ymax = _mm_cvtsd_f64(_mm_unpackhi_pd(hi_, hi_));
#else
    const double xmin = xmin_, xmax = xmax_, ymin = ymin_, ymax = ymax_;
#endif
    PixelBounds b{0, 0, 0, 0};
    if (!(xmax >= xmin) || !(ymax >= ymin)) return b;  // no vertices, or NaN
    // Clamped before the int conversion so far-off instances cannot overflow.
    auto cell = [](double v, int hi) {
      v = std::clamp(v, -1.0, static_cast<double>(hi) + 1.0);
      const int t = static_cast<int>(v);  // floor without a libm call: v >= -1 here
      return t - (static_cast<double>(t) > v);
    };
    b.x0 = std::max(0, cell(xmin, width));
    b.x1 = std::min(width, cell(xmax, width) + 1);
    b.y0 = std::max(0, cell(ymin, height));
    b.y1 = std::min(height, cell(ymax, height) + 1);
    return b;
  }

 private:
#if defined(__SSE2__)
  __m128d c0_, c1_, c2_, off_, lo_ = _mm_set1_pd(1e300), hi_ = _mm_set1_pd(-1e300);
#else
  const InstanceTransform& t_;
  double xmin_ = 1e300, xmax_ = -1e300, ymin_ = 1e300, ymax_ = -1e300;
#endif
};

InstanceTransform subsampled_transform(const Instance& inst, int y_subsamples) {
  InstanceTransform t = instance_transform(inst);
  t.linear.row(1) *= y_subsamples;
  t.offset.y() *= y_subsamples;
  return t;
}

}  // namespace

PixelBounds project_points(const Shape& shape, const Instance& inst, int width, int height, Eigen::Vector2d* out,
                           int y_subsamples) {
  const InstanceTransform t = subsampled_transform(inst, y_subsamples);
  Projector p(t);
  const auto& pos = shape.mesh.positions;
  const std::size_t n = pos.size();  // held: the stores below could alias the vector for the compiler
  for (std::size_t i = 0; i < n; ++i) p.project(pos[i], out[i]);
  return p.bounds(width, height * y_subsamples);
}

PixelBounds project_loop(const Shape& shape, const Instance& inst, int width, int height, RasterScratch& s,
                         raster_detail::LoopPoints& loop) {
  const auto& pos = shape.mesh.positions;
  const std::size_t n = shape.convex_loop.size(), off = shape.off_loop.size();
  if (n + off != pos.size()) {  // a shape made without its off-loop vertices: project all, then gather
    const PixelBounds b = project_instance(shape, inst, width, height, s);
    loop = raster_detail::gather_loop(shape, s.screen.data(), s);
    return b;
  }
  const InstanceTransform t = instance_transform(inst);
  Projector p(t);
  s.loop.resize(n);
  Eigen::Vector2d* const q = s.loop.data();
  const std::uint32_t* const index = shape.convex_loop.data();
  if (n == 0) {
    loop = raster_detail::loop_points(q, 0);
  } else {
    // The top and bottom vertices as loop_points() picks them (the first lowest and the first
    // highest y), found while projecting rather than in a second pass over the loop.
    p.project(pos[index[0]], q[0]);
    double ytop = q[0].y(), ybottom = ytop;
    int top = 0, bottom = 0;
    for (std::size_t i = 1; i < n; ++i) {
      p.project(pos[index[i]], q[i]);
      const double y = q[i].y();
      if (y < ytop) ytop = y, top = static_cast<int>(i);
      if (y > ybottom) ybottom = y, bottom = static_cast<int>(i);
    }
    loop = {q, static_cast<int>(n), top, bottom};
  }
  Eigen::Vector2d unused;
  for (std::uint32_t v : shape.off_loop) p.project(pos[v], unused);
  return p.bounds(width, height);
}

}  // namespace lp
