#include "framework/export/scene_frame.h"

#include <algorithm>
#include <cmath>

#include "framework/render/raster.h"

namespace lp {

NodeTrs node_trs(const Instance& inst, const SceneFrame& frame, const NodeTrs* previous) {
  const double m = frame.metres_per_pixel;
  NodeTrs n;
  n.translation = {(inst.x - 0.5 * frame.width) * m, (0.5 * frame.height - inst.y) * m, 0.0};
  // The rasterizer's own matrix, so the scene and the render cannot drift apart.
  Eigen::Quaterniond q(instance_rotation(inst));
  q.normalize();
  const bool flip = previous ? (q.x() * previous->rotation[0] + q.y() * previous->rotation[1] +
                                q.z() * previous->rotation[2] + q.w() * previous->rotation[3]) < 0.0
                             : q.w() < 0.0;
  const double s = flip ? -1.0 : 1.0;
  n.rotation = {s * q.x(), s * q.y(), s * q.z(), s * q.w()};
  const double k = inst.scale * m;
  n.scale = {k, k, k};
  return n;
}

OrthoCamera ortho_camera(const SceneFrame& frame, double max_scale_px) {
  const double m = frame.metres_per_pixel;
  // Depth range [-reach, reach] around the plane, with one pixel of margin on each side.
  const double reach = std::max(max_scale_px, 1.0) * m + m;
  OrthoCamera c;
  c.xmag = 0.5 * frame.width * m;
  c.ymag = 0.5 * frame.height * m;
  c.z = 2.0 * reach;
  c.znear = reach * 0.5;
  c.zfar = 3.0 * reach + m;
  return c;
}

}  // namespace lp
