#pragma once
// A shape pattern: instances of elemental shapes on the image plane. This is also the public
// pattern file format (docs/pattern-format.md); the field names here are the file's.
#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace lp {

struct Instance {
  double x = 0.0;      // centre, pixels, origin top-left, y down
  double y = 0.0;
  double scale = 1.0;  // pixels: the on-screen size of the unit shape (largest bbox side 1)
  std::array<double, 3> rotation{0.0, 0.0, 0.0};  // degrees about the model's x, y, z axes; rz turns in the image plane
  int shape = 0;                                   // index into Pattern::shapes
  std::array<float, 3> color{1.0f, 1.0f, 1.0f};   // linear-free display values in [0, 1]

  bool operator==(const Instance&) const = default;
};

struct Pattern {
  int width = 0;   // render size, pixels
  int height = 0;
  // Shape specs: "builtin:triangle" | "builtin:square" | "builtin:circle" | "builtin:leaf" or a
  // .gltf/.glb path. Paths are kept absolute in memory and written relative to the file.
  std::vector<std::string> shapes;
  std::vector<Instance> instances;
};

inline constexpr int kPatternFormatVersion = 1;

}  // namespace lp
