#pragma once
// DIR/animation.h5: the record of one animation (the fidelity of every frame and the settings that
// made it), for the analysis scripts. The run file or pattern animated is input and is never
// written to: animating one run into two folders gives two records, each in its own folder.
//   /animation/z_frame        float64[frames]: z of each frame against the guide (the run's
//                             objective, on the binary render of the frame's pose)
//   /animation/motion_frame   float64[frames]: the visible motion, the fraction of pixels whose
//                             binary coverage differs from the previous frame's (frame 0: from
//                             the last frame of a finished loop, else NaN); attribute motion, its
//                             mean (schema 2)
//   /animation/flicker_frame  float64[frames], one layer scored by mean_abs only: the visible motion
//                             weighted by |1 - 2G| where it happens (flicker_bound.h), NaN where
//                             motion_frame is; attribute z_flicker_bound = z_LB + mean / 2, a lower
//                             bound on the mean of z_frame, written for a finished loop (schema 3)
//   /animation  attributes:   z_static (z of the unmoved pattern), fps, frames, seed,
//                             stopped (1 if the artist stopped early), loop (1 if the motion is
//                             periodic over the frames: a seamless loop), schema_version,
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
#include <optional>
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
  std::vector<double> motion_frame;
  std::vector<LayerFidelity> layers;  // layered scenes only
  double z_static = 0.0;
  double fps = 30.0;
  std::uint64_t seed = 0;
  bool stopped = false;
  std::string config_json;
  std::string source;
  bool loop = false;                      // every layer's motion is periodic over the frames
  std::vector<double> flicker_frame;      // empty: not written
  std::optional<double> z_flicker_bound;  // from a finished loop of flicker_frame
};

inline constexpr int kAnimationFileSchema = 3;  // 2: motion_frame; 3: flicker_frame; the rest as in 1

void write_animation_file(const std::filesystem::path& path, const AnimationRecord& record);

}  // namespace lp
