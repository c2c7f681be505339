#include "framework/render/raster.h"

#include <cmath>
#include <numbers>

#include <Eigen/Geometry>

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

PixelBounds project_points(const Shape& shape, const Instance& inst, int width, int height, Eigen::Vector2d* out,
                           int y_subsamples) {
  InstanceTransform t = instance_transform(inst);
  t.linear.row(1) *= y_subsamples;
  t.offset.y() *= y_subsamples;
  height *= y_subsamples;
  const auto& pos = shape.mesh.positions;
  double xmin = 1e300, xmax = -1e300, ymin = 1e300, ymax = -1e300;
  for (std::size_t i = 0; i < pos.size(); ++i) {
    const Eigen::Vector2d p = t.linear * pos[i] + t.offset;
    out[i] = p;
    xmin = std::min(xmin, p.x());
    xmax = std::max(xmax, p.x());
    ymin = std::min(ymin, p.y());
    ymax = std::max(ymax, p.y());
  }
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

}  // namespace lp
