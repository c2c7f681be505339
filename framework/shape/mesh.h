#pragma once
// A triangle mesh in model space. Elemental shapes are flattened into one of these.
#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace lp {

struct Mesh {
  std::vector<Eigen::Vector3d> positions;
  std::vector<std::array<std::uint32_t, 3>> triangles;  // indices into positions
};

}  // namespace lp
