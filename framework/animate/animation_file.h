#pragma once
// DIR/animation.h5 (and, when animating a run file, the run itself): the fidelity of every
// animated frame, for the analysis scripts.
//   /animation/z_frame        float64[frames]: z of each frame against the guide
//   /animation  attributes:   z_static (z of the unmoved pattern), fps, frames, seed,
//                             stopped (1 if the artist stopped early), schema_version,
//                             config (JSON text), source (the pattern or run file),
//                             git_commit, lightplan_version
//   /animation/layers/<k>/z_frame  float64[frames], for a layered scene: each layer's pose against
//                             that layer's guide; attributes name, z_static. /animation/z_frame
//                             and z_static are then the means over these layers.
// Written once at the end through a temporary name, so it is whole or absent. (The optimizer's
// run.h5 is appended to while it runs; an animation's z values are a few kB, so one write is
// simpler and just as safe.)
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace lp {

struct LayerFidelity {
  std::string name;
  std::vector<double> z_frame;
  double z_static = 0.0;
};

struct AnimationRecord {
  std::vector<double> z_frame;
  std::vector<LayerFidelity> layers;  // layered scenes only
  double z_static = 0.0;
  double fps = 30.0;
  std::uint64_t seed = 0;
  bool stopped = false;
  std::string config_json;
  std::string source;
};

inline constexpr int kAnimationFileSchema = 1;

void write_animation_file(const std::filesystem::path& path, const AnimationRecord& record);

// The same /animation group added to (or replacing the one in) the optimizer's run file, so the
// run holds its animation's fidelity next to its optimization curve.
void add_animation_to_run(const std::filesystem::path& run, const AnimationRecord& record);
bool run_has_animation(const std::filesystem::path& run);

}  // namespace lp
