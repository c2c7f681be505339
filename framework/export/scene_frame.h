#pragma once
// The 3D frame an exported scene lives in (docs/export-format.md). The image plane is the glTF XY
// plane at Z = 0 seen from +Z, +Y up, image centre at the origin:
//   pixel (px, py)  ->  ((px - W/2) m, (H/2 - py) m, 0),      m = metres per pixel
// and an instance becomes a node over the shape's unit mesh with
//   translation = that point, rotation = Rz(rz) Ry(ry) Rx(rx), scale = scale_px * m (uniform),
// so an orthographic camera at +Z looking down -Z with xmag = W/2 m, ymag = H/2 m sees exactly
// what lightplan renders: screen = (x + scale p.x, y - scale p.y), p = Rz Ry Rx v.
#include <array>

#include <Eigen/Geometry>

#include "framework/image/colour.h"  // glTF colour factors are linear, lightplan colours display values
#include "framework/pattern/pattern.h"

namespace lp {

struct SceneFrame {
  int width = 0;
  int height = 0;
  double metres_per_pixel = 0.01;
};

struct NodeTrs {
  std::array<double, 3> translation{};
  std::array<double, 4> rotation{0.0, 0.0, 0.0, 1.0};  // quaternion, glTF order x y z w
  std::array<double, 3> scale{1.0, 1.0, 1.0};
};

// The node of one instance. The quaternion is the one of the two (q, -q) with w >= 0, unless
// `previous` is given: then the one nearer to it, so slerp between keys never takes the long way.
NodeTrs node_trs(const Instance& inst, const SceneFrame& frame, const NodeTrs* previous = nullptr);

struct OrthoCamera {
  double xmag = 1.0, ymag = 1.0;  // half the view's width and height, metres
  double z = 1.0;                 // the camera node's height above the image plane
  double znear = 0.1, zfar = 2.0;
};
// A camera whose depth range holds every instance of scale up to `max_scale_px` (a unit mesh
// reaches at most sqrt(3)/2 from its centre, so |z| <= 0.87 scale m).
OrthoCamera ortho_camera(const SceneFrame& frame, double max_scale_px);

}  // namespace lp
