#include "framework/shape/shape.h"

#include <Eigen/Geometry>

#include "framework/core/error.h"

namespace lp {

namespace {

// Triangles whose projection onto the image plane has no area contribute no pixels; triangles
// with no 3D area at all are dropped.
Mesh drop_degenerate(Mesh m) {
  Mesh out;
  out.positions = std::move(m.positions);
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d e1 = out.positions[t[1]] - out.positions[t[0]];
    const Eigen::Vector3d e2 = out.positions[t[2]] - out.positions[t[0]];
    if (e1.cross(e2).squaredNorm() > 0.0) out.triangles.push_back(t);
  }
  return out;
}

}  // namespace

UnitMesh unit_mesh(const std::string& spec, Mesh raw) {
  Mesh m = drop_degenerate(std::move(raw));
  if (m.triangles.empty()) fail_input(spec, "has no triangle of non-zero size");
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = Eigen::Vector3d::Constant(-1e300);
  for (const auto& t : m.triangles)
    for (auto i : t) {
      lo = lo.cwiseMin(m.positions[i]);
      hi = hi.cwiseMax(m.positions[i]);
    }
  if (!lo.allFinite() || !hi.allFinite()) fail_input(spec, "has vertex positions that are not finite");
  const double side = (hi - lo).maxCoeff();
  if (!(side > 0.0)) fail_input(spec, "has no extent");
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  for (auto& p : m.positions) p = (p - centre) / side;
  UnitMesh out;
  out.mesh = std::move(m);
  out.flat = (hi.z() - lo.z()) <= 1e-9 * side;
  return out;
}

}  // namespace lp
