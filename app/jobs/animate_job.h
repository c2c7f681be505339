#pragma once
// What `lightplan animate` does after reading its flags, shared with the studio: prepare_animation
// reads the run (or pattern) and the config, checks every output and loads every layer's shapes,
// guide and blur before anything is written; run_animation_job renders the frames, feeds the
// video and writes animation.h5 (the input is only read). With `preview`, nothing is written:
// the frames go only to the on_frame hook (the studio's in-page preview).
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/jobs/job_warnings.h"
#include "app/jobs/animate_config.h"
#include "framework/animate/animator.h"
#include "framework/animate/run_input.h"
#include "framework/track/run_pattern.h"
#include "framework/objective/objective.h"
#include "framework/post/blur.h"
#include "framework/post/frame_writer.h"
#include "framework/post/video_writer.h"
#include "framework/shape/shape.h"

namespace lp::jobs {

struct AnimateRequest {
  std::filesystem::path input;     // RUN.h5 or PATTERN.json
  std::filesystem::path config;    // CONFIG.json (its name, for messages and relative paths)
  WarnFn warn;                     // what a front end does with a warning (a shape's, say); required
  std::optional<Json> config_doc;  // the config itself when it is not read from `config`
  long long frames = 0;
  std::filesystem::path dir;  // output folder
  std::optional<std::filesystem::path> video;
  bool sequence = true;
  std::optional<std::filesystem::path> guide;  // overrides the config's (flat scenes only)
  std::optional<int> threads;
  std::string ffmpeg = "ffmpeg";
  bool force = false;
  bool preview = false;  // write nothing
};

struct AnimateInput {
  std::vector<RunLayer> layers;  // one for a pattern file or a flat run
  bool is_run = false;           // shape errors then name the run's /pattern
  bool layered = false;
  std::vector<std::string> unfinished;  // layers of a run that stopped before them
};

struct PreparedAnimation {
  AnimateRequest request;
  AnimateInput in;
  AnimateConfig config;
  int width = 0, height = 0;
  double fps = 30.0;
  bool loop = true;  // every layer's motion periodic over the sequence
  std::vector<ShapeSet> shapes;
  std::vector<std::unique_ptr<Objective>> fidelity;  // per layer with a guide: the frames' z
  std::vector<std::optional<SoftShadowBlur>> blur;
  AnimationJob job;  // points into the members above: a PreparedAnimation never moves
  std::optional<FrameWriter> writer;
  std::filesystem::path record_path;
  VideoSettings video_settings;
  std::vector<double> z_static;
  double z_static_mean = 0.0;
  int with_guide = 0;
};

struct AnimateHooks {
  std::function<bool()> stop_requested;
  std::function<void(long long done)> progress;
  std::function<void(long long index, const Image& frame)> on_frame;
};

// Throws InputError (naming the file and field, or the flag) for bad input, before writing.
std::unique_ptr<PreparedAnimation> prepare_animation(AnimateRequest request);
AnimationResult run_animation_job(PreparedAnimation& p, const AnimateHooks& hooks);

}  // namespace lp::jobs
