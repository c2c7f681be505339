// The body of `lightplan animate`, moved here from app/cli/cmd_animate.cpp so the studio runs the
// same code. Every input is checked before anything is written.
#include "app/jobs/animate_job.h"

#include <algorithm>
#include <cstdio>

#include "app/jobs/shapes_of.h"
#include "app/jobs/layer_names.h"
#include "framework/animate/animation_file.h"
#include "framework/animate/in_motion_objective.h"
#include "framework/core/error.h"
#include "framework/core/memory_budget.h"
#include "framework/core/output_file.h"
#include "framework/image/guide.h"
#include "framework/pattern/pattern_io.h"
#include "framework/render/shape_loader.h"
#include "framework/track/run_pattern.h"

namespace lp::jobs {

namespace fs = std::filesystem;

namespace {

AnimateInput load_input(const fs::path& path) {
  AnimateInput in;
  if (path.extension() == ".h5" || path.extension() == ".hdf5" || is_hdf5_file(path)) {
    in.is_run = true;
    in.layers = load_run_layers(path, {}, &in.unfinished);
    in.layered = !in.layers.front().name.empty();
  } else {
    in.layers.push_back(RunLayer{.pattern = load_pattern(path)});
  }
  return in;
}

// The run's layers must be the config's, in order: the config says how each one moves and looks.
// Layers the run never finished are left out of the animation (prepare_animation warns).
void match_layers(const AnimateInput& in, AnimateConfig& config, const fs::path& input, const fs::path& config_path) {
  std::vector<std::string> run_names, config_names;
  for (const auto& l : in.layers) run_names.push_back(l.name);
  run_names.insert(run_names.end(), in.unfinished.begin(), in.unfinished.end());
  for (const auto& l : config.layers) config_names.push_back(l.name);
  if (in.layered && !config.layered)
    fail_input(input.string(), "is a layered run (layers: " + names_of(run_names) + "), but " +
                                   (config_path.empty() ? std::string("no config was given, and the defaults have")
                                                        : config_path.string() + " has") +
                                   " no \"layers\": animate it with the layered config it was optimized from");
  if (!in.layered && config.layered)
    fail_input(config_path.string(), "/layers: the config has " + std::to_string(config.layers.size()) +
                                         " layers, but " + input.string() +
                                         " holds one pattern: animate the run file that 'lightplan "
                                         "optimize' wrote for this config");
  if (run_names != config_names)
    fail_input(config_path.string(), "/layers: the config's layers (" + names_of(config_names) +
                                         ") are not the run's (" + names_of(run_names) + ")");
  config.layers.resize(in.layers.size());
  for (const auto& l : in.layers)
    if (l.pattern.width != in.layers.front().pattern.width || l.pattern.height != in.layers.front().pattern.height)
      fail_input(input.string(), "layer '" + l.name + "' is not the size of the first layer");
}

// A run optimized in motion (objective in_motion) plays the motion it was scored in: given no
// config of its own, animate takes the run's recorded "animation" block and seed; a config whose
// motion differs, or a sequence of another length than the objective's loop, plays another
// motion, which is said.
void play_what_was_optimized(const AnimateInput& in, AnimateConfig& config, const AnimateRequest& r,
                             const fs::path& input) {
  for (std::size_t k = 0; k < in.layers.size(); ++k) {
    const RunLayer& rl = in.layers[k];
    if (!rl.objective.is_object() || !rl.objective.contains("type") || rl.objective["type"] != "in_motion") continue;
    const std::string src =
        input.string() + (in.layered ? ": /layers/" + std::to_string(k) : std::string()) + " attribute config";
    const bool no_config = r.config.empty() && (!r.config_doc || (r.config_doc->is_object() && r.config_doc->empty()));
    if (rl.config.is_object()) {
      ObjectReader root(rl.config, src, "");
      const AnimationOptions scored =
          parse_animation_options(root.find("animation"), src, root.unsigned_integer("seed", 1));
      if (no_config) config.layers[k].animation = scored;
      else if (!(config.layers[k].animation == scored))
        r.warn(input.string() + ": optimized in motion, and " +
               (r.config.empty() ? std::string("the config given") : r.config.string()) +
               " gives another motion (its \"animation\" and \"seed\"), so the frames are not the ones the "
               "optimizer scored; leave the config out to play those");
    }
    const Json& loop = rl.objective.contains("loop") ? rl.objective["loop"] : Json(InMotionObjective::Options{}.loop);
    if (loop.is_number_integer() && loop.get<long long>() != r.frames)
      r.warn(input.string() + ": optimized in motion over a loop of " + std::to_string(loop.get<long long>()) +
             " frames (/objective/loop); --frames " + std::to_string(r.frames) + " plays another motion");
  }
}

// Every layer at the first's frame rate; a looping sequence no longer than its excitations.
void check_motion(PreparedAnimation& p) {
  const AnimateRequest& r = p.request;
  const double fps = p.fps = p.config.layers.front().animation.fps;
  p.loop = true;
  for (const auto& l : p.config.layers) {
    if (l.animation.fps != fps)
      fail_input(l.source, "/animation/fps = " + quote_number(l.animation.fps) +
                               ": every layer must run at the first's " + quote_number(fps) + " fps");
    if (l.animation.loop && r.frames > kMaxLoopFrames)
      fail_input("--frames", std::to_string(r.frames) + ": a looping motion (" + l.source +
                                 ": /animation/loop, true by default) "
                                 "repeats after the sequence, at most " +
                                 std::to_string(kMaxLoopFrames) + " frames; add \"loop\": false for a longer one");
    p.loop = p.loop && l.animation.loop;
  }
}

void prepare_video(PreparedAnimation& p) {
  const AnimateRequest& r = p.request;
  if (!r.video) return;
  check_output_path(*r.video, r.force);
  VideoSettings& v = p.video_settings;
  v.width = p.width;
  v.height = p.height;
  v.fps = p.fps;
  v.preset = p.config.frames.preset;
  v.crf = p.config.frames.crf;
  v.ffmpeg = r.ffmpeg;
  if (find_program(v.ffmpeg).empty())
    fail_input("--video", "no '" + v.ffmpeg + "' program on PATH (install ffmpeg, or leave out --video)");
}

// The frames, the record and the video: refused if they exist (without --force), would replace
// an input, or cannot replace what is there.
void check_outputs(PreparedAnimation& p) {
  const AnimateRequest& r = p.request;
  const AnimateConfig& config = p.config;
  const FrameWriter& writer = p.writer.emplace(
      SequenceSettings{r.dir, config.frames.name, config.frames.extension(), config.frames.start_number});
  p.record_path = r.dir / "animation.h5";
  const bool any_guide =
      std::any_of(config.layers.begin(), config.layers.end(), [](const auto& l) { return l.guide.has_value(); });
  std::error_code ec;
  if (!r.preview) check_output_folder(r.dir);
  if (!r.force && !r.preview) {
    if (r.sequence && fs::exists(writer.path_for(0), ec))
      fail_input(writer.path_for(0).string(), "already exists (use --force to overwrite)");
    if (any_guide && fs::exists(p.record_path, ec))
      fail_input(p.record_path.string(), "already exists (use --force to overwrite)");
  }
  std::vector<fs::path> inputs = {r.input};
  if (!r.config.empty()) inputs.push_back(r.config);
  for (std::size_t k = 0; k < p.in.layers.size(); ++k) {
    const auto spec_inputs = pattern_inputs(r.input, p.in.layers[k].pattern);
    inputs.insert(inputs.end(), spec_inputs.begin() + 1, spec_inputs.end());
    if (config.layers[k].guide) inputs.push_back(*config.layers[k].guide);
    if (config.layers[k].blur) inputs.push_back(config.layers[k].blur->filter_image);
  }
  if (r.preview) return;
  std::vector<fs::path> outputs = {p.record_path};
  if (r.video) outputs.push_back(*r.video);
  for (const fs::path& f : inputs)
    if (const long long k = writer.index_of(f); r.sequence && k >= 0 && k < r.frames)
      outputs.push_back(writer.path_for(k));
  refuse_outputs_over_inputs(outputs, inputs);
  for (const fs::path& path : {p.record_path, writer.path_for(0)})  // the others go through check_output_path
    if (const std::string problem = replace_problem(path); !problem.empty()) fail_output(path.string(), problem);
}

// The objective layer k's frames are scored by: the config's, else the run's own (so the frames'
// z is the optimizer's), else the default; a run optimized in motion, by its base.
ObjectiveConfig frame_objective_of(const PreparedAnimation& p, std::size_t k) {
  const AnimateLayerConfig& lc = p.config.layers[k];
  const RunLayer& rl = p.in.layers[k];
  const std::string& input = p.request.input.string();
  const ObjectiveConfig objective =
      lc.objective ? *lc.objective
      : rl.objective.is_object()
          ? read_objective(
                rl.objective,
                input + (p.in.layered ? ": /layers/" + std::to_string(k) : std::string()) + " attribute config",
                "/objective")
          : read_objective(Json::object(), input, "/objective");
  return frame_objective(objective);
}

// Everything a layer needs, loaded and checked before anything is written: an oversized or
// unreadable filter image is an input error. Each blur's kernel spectrum is computed here once.
void prepare_layers(PreparedAnimation& p) {
  const std::size_t nl = p.in.layers.size();
  p.shapes.resize(nl);
  p.fidelity.resize(nl);
  p.blur.resize(nl);
  for (std::size_t k = 0; k < nl; ++k) {
    AnimateLayerConfig& lc = p.config.layers[k];
    Pattern& pattern = p.in.layers[k].pattern;
    p.shapes[k] =
        load_shapes_of(pattern.shapes, p.in.is_run ? p.request.input.string() + " /pattern" : p.request.input.string(),
                       p.request.warn);
    if (lc.guide)
      p.fidelity[k] = make_objective(frame_objective_of(p, k),
                                     load_guide(*lc.guide, p.width, p.height, lc.guide_options), p.shapes[k]);
    AnimationLayer layer;
    layer.pattern = &pattern;
    layer.shapes = &p.shapes[k];
    layer.motion = lc.animation;
    layer.style = lc.frames.style;
    layer.fidelity = p.fidelity[k].get();
    apply_colors(pattern, lc.frames, lc.seed);
    if (lc.blur) {
      p.blur[k].emplace(*lc.blur, p.width, p.height, layer_blur_channels(layer, k));
      if (!p.blur[k]->is_identity()) layer.blur = &*p.blur[k];
    }
    p.job.layers.push_back(layer);
  }
}

// z of the still pattern of each layer with a guide, and their mean.
void score_still(PreparedAnimation& p) {
  const std::size_t nl = p.in.layers.size();
  p.z_static.assign(nl, 0.0);
  for (std::size_t k = 0; k < nl; ++k) {
    if (!p.fidelity[k]) continue;
    p.z_static[k] = p.fidelity[k]->evaluate(p.in.layers[k].pattern);
    p.z_static_mean += p.z_static[k];
    ++p.with_guide;
  }
  if (p.with_guide > 0) p.z_static_mean /= p.with_guide;
  if (p.request.preview) p.with_guide = 0;  // no record either
}

}  // namespace

std::unique_ptr<PreparedAnimation> prepare_animation(AnimateRequest request) {
  require_warn_sink(request.warn, "AnimateRequest");
  auto prepared = std::make_unique<PreparedAnimation>();
  PreparedAnimation& p = *prepared;
  p.request = std::move(request);
  const AnimateRequest& r = p.request;
  const fs::path& input = r.input;
  AnimateInput& in = p.in = load_input(input);
  AnimateConfig& config = p.config =
      r.config_doc ? read_animate_config(*r.config_doc, r.config) : read_animate_config(r.config);
  match_layers(in, config, input, r.config);
  const std::size_t nl = in.layers.size();
  p.width = in.layers.front().pattern.width;
  p.height = in.layers.front().pattern.height;
  check_render_memory(p.width, p.height, kAnimateBytesPerPixel * nl, input.string() + ": the pattern's size");
  for (std::size_t k = 0; k < nl; ++k)
    if (!config.layers[k].guide && !in.layers[k].guide_path.empty())
      config.layers[k].guide = fs::path(in.layers[k].guide_path);
  if (r.threads) config.threads = *r.threads;
  if (r.guide) {
    if (config.layered) fail_input("--guide", "a layered scene takes each layer's guide from its config or its run");
    config.layers.front().guide = *r.guide;
  }
  play_what_was_optimized(in, config, r, input);
  check_motion(p);
  prepare_video(p);
  check_outputs(p);
  prepare_layers(p);
  if (!r.preview) {
    make_output_folder(r.dir);  // the last check, and the first thing written
    if (r.video) make_output_folders({*r.video});
  }
  warn_unfinished(input, in.layers, in.unfinished, r.preview ? "previewing" : "animating", r.warn);
  score_still(p);
  return prepared;
}

AnimationResult run_animation_job(PreparedAnimation& p, const AnimateHooks& hooks) {
  const AnimateRequest& r = p.request;
  std::unique_ptr<VideoWriter> video;
  if (r.video && !r.preview) video = std::make_unique<VideoWriter>(*r.video, p.video_settings);
  AnimationJob& job = p.job;
  job.frames = r.frames;
  job.loop = p.loop;
  job.binary_frames = p.config.frames.binary;
  job.sequence = r.sequence && !r.preview ? &*p.writer : nullptr;
  job.video = video.get();
  job.stop_requested = hooks.stop_requested;
  job.progress = hooks.progress;
  job.on_frame = hooks.on_frame;
  const AnimationResult result = run_animation(job);
  if (video) video->finish();

  if (p.with_guide > 0) {
    const std::size_t nl = p.in.layers.size();
    const AnimationRecord record = [&] {
      AnimationRecord rec{result.z,        result.motion,  {},
                          p.z_static_mean, p.fps,          p.config.layers.front().animation.seed,
                          result.stopped,  p.config.text,  fs::absolute(r.input).string(),
                          p.loop,          result.flicker, result.z_flicker_bound};
      if (p.config.layered)
        for (std::size_t k = 0; k < nl; ++k)
          if (p.fidelity[k]) rec.layers.push_back(LayerFidelity{p.in.layers[k].name, result.layer_z[k], p.z_static[k]});
      return rec;
    }();
    write_animation_file(p.record_path, record);  // the input, run file or pattern, is only read
  }
  return result;
}

}  // namespace lp::jobs
