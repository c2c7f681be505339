#pragma once
// DIR/animation.h5: the fidelity of every animated frame, for the analysis scripts.
//   /animation/z_frame        float64[frames]: z of each frame against the guide
//   /animation  attributes:   z_static (z of the unmoved pattern), fps, frames, seed,
//                             stopped (1 if the artist stopped early), schema_version,
//                             config (JSON text), source (the pattern or run file),
//                             git_commit, lightplan_version
// Written once at the end through a temporary name, so it is whole or absent. (The optimizer's
// run.h5 is appended to while it runs; an animation's z values are a few kB, so one write is
// simpler and just as safe.)
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace lp {

struct AnimationRecord {
  std::vector<double> z_frame;
  double z_static = 0.0;
  double fps = 30.0;
  std::uint64_t seed = 0;
  bool stopped = false;
  std::string config_json;
  std::string source;
};

inline constexpr int kAnimationFileSchema = 1;

void write_animation_file(const std::filesystem::path& path, const AnimationRecord& record);

}  // namespace lp
