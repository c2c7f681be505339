#include "tests/support/blender_probe.h"

#include <Eigen/Geometry>

namespace lp::test {

Eigen::Matrix4d blender_world_matrix(const NodeTrs& n) {
  const Eigen::Quaterniond q(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);
  const Eigen::Affine3d a = Eigen::Translation3d(n.translation[0], n.translation[1], n.translation[2]) * q *
                            Eigen::Scaling(n.scale[0], n.scale[1], n.scale[2]);
  Eigen::Matrix4d c = Eigen::Matrix4d::Zero();
  c(0, 0) = 1, c(1, 2) = -1, c(2, 1) = 1, c(3, 3) = 1;
  return c * a.matrix() * c.transpose();
}

nlohmann::json probe_json(const CliResult& b) {
  const auto at = b.out.find("LIGHTPLAN_JSON ");
  if (at == std::string::npos) {
    ADD_FAILURE() << "no LIGHTPLAN_JSON line from Blender:\n" << b.out << b.err;
    return nullptr;
  }
  return nlohmann::json::parse(b.out.substr(at + 15, b.out.find('\n', at) - at - 15));
}

}  // namespace lp::test
