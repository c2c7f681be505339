// lightplan animate: sways an optimized pattern (paper section 4.2) and writes frames, video
// and the per-frame fidelity. Every input is checked before anything is written; Ctrl-C (or
// SIGTERM) finishes the frames in flight, closes the video properly and exits 0 with
// "stopped after N frames" (the outputs are whole and usable, so it is not a failure); a second
// Ctrl-C kills at once.
#include <csignal>
#include <cstdio>

#include <algorithm>
#include <atomic>
#include <memory>
#include <optional>

#include <tbb/global_control.h>

#include "framework/animate/animation_file.h"
#include "framework/animate/animator.h"
#include "framework/animate/run_input.h"
#include "app/cli/animate_config.h"
#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "app/cli/common_options.h"
#include "app/cli/layer_names.h"
#include "app/cli/progress_line.h"
#include "framework/core/error.h"
#include "framework/core/memory_budget.h"
#include "framework/core/output_file.h"
#include "framework/image/guide.h"
#include "framework/optimize/stop.h"
#include "framework/pattern/pattern_io.h"
#include "framework/render/shape_loader.h"
#include "framework/track/run_pattern.h"

namespace lp::cli {

namespace fs = std::filesystem;

namespace {

std::string ffmpeg_hint_quote(const std::string& s) {
  if (s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./%=:,+") == std::string::npos)
    return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// A path for the printed ffmpeg command that ffmpeg cannot take for an option ("-x.mp4").
std::string not_an_option(const std::string& path) { return path.rfind('-', 0) == 0 ? "./" + path : path; }

struct Input {
  std::vector<RunLayer> layers;  // one for a pattern file or a flat run
  bool is_run = false;  // shape errors then name the run's /pattern
  bool layered = false;
  std::vector<std::string> unfinished;  // layers of a run that stopped before them
};

Input load_input(const fs::path& path) {
  Input in;
  if (path.extension() == ".h5" || path.extension() == ".hdf5" || is_hdf5_file(path)) {
    in.is_run = true;
    in.layers = load_run_layers(path, {}, &in.unfinished);
    in.layered = !in.layers.front().name.empty();
  } else {
    in.layers.push_back(RunLayer{"", load_pattern(path), ""});
  }
  return in;
}

// The run's layers must be the config's, in order: the config says how each one moves and looks.
// Layers the run never finished are left out of the animation (the caller warns).
void match_layers(const Input& in, AnimateConfig& config, const fs::path& input, const fs::path& config_path) {
  std::vector<std::string> run_names, config_names;
  for (const auto& l : in.layers) run_names.push_back(l.name);
  run_names.insert(run_names.end(), in.unfinished.begin(), in.unfinished.end());
  for (const auto& l : config.layers) config_names.push_back(l.name);
  if (in.layered && !config.layered)
    fail_input(input.string(), "is a layered run (layers: " + names_of(run_names) + "), but " + config_path.string() +
                                   " has no \"layers\": animate it with the layered config it was optimized from");
  if (!in.layered && config.layered)
    fail_input(config_path.string(), "/layers: the config has " + std::to_string(config.layers.size()) + " layers, but " +
                                         input.string() + " holds one pattern: animate the run file that 'lightplan "
                                         "optimize' wrote for this config");
  if (run_names != config_names)
    fail_input(config_path.string(), "/layers: the config's layers (" + names_of(config_names) + ") are not the run's (" +
                                         names_of(run_names) + ")");
  config.layers.resize(in.layers.size());
  for (const auto& l : in.layers)
    if (l.pattern.width != in.layers.front().pattern.width || l.pattern.height != in.layers.front().pattern.height)
      fail_input(input.string(), "layer '" + l.name + "' is not the size of the first layer");
}

}  // namespace

int cmd_animate(int argc, char** argv, int first) {
  Args args("animate", "lightplan animate (RUN.h5 | PATTERN.json) CONFIG.json --frames N -o DIR [--video OUT.mp4]",
            "Animates a pattern with harmonic motion driven by 1/f^beta excitations: groups found by fuzzy C-means\n"
            "sway along the wind, each instance turns and shifts on its own. Writes DIR/name.%04d.png (or .exr,\n"
            ".tif; see the config's \"frames\" block), optionally an H.264 MP4 through the ffmpeg program, and\n"
            "DIR/animation.h5 with every frame's z against the guide. Ctrl-C stops after the current frame and\n"
            "still closes the video properly. 'lightplan options animation frames blur' lists the config's keys.");
  args.positional("INPUT", "the pattern file (PATTERN.json) or the optimizer's run file (RUN.h5)");
  args.positional("CONFIG.json", "the config: its \"animation\", \"frames\" and \"blur\" blocks, \"seed\", \"threads\", \"guide\",\n"
                                 "and \"layers\" for a layered run (each layer moves, looks and blurs by its own blocks)");
  args.option("frames", "N", "number of frames to write");
  args.option("output", "DIR", "output folder (created if missing)");
  args.option("video", "OUT.mp4", "also encode an H.264 MP4 (yuv420p) with ffmpeg");
  args.flag("no-sequence", "write no image files (only the video and animation.h5)");
  args.option("guide", "G", "guide image for per-frame z (overrides the config's guide)");
  args.option("threads", "N", "worker threads (overrides the config; 0: all cores)");
  args.option("ffmpeg", "PROGRAM", "the ffmpeg program to run", "ffmpeg");
  args.flag("force", "overwrite existing frames, video and animation.h5");
  if (!args.parse(argc, argv, first)) return 0;

  if (!args.has("frames")) fail_input("animate", "missing --frames N (see 'lightplan animate --help')");
  const long long frames = args.get_int("frames", 0);
  if (frames < 1 || frames > 1'000'000'000) fail_input("--frames", std::to_string(frames) + ": must be a frame count >= 1");
  if (!args.has("output")) fail_input("animate", "missing -o DIR (see 'lightplan animate --help')");
  const fs::path dir = args.get("output");
  const bool force = args.flag_set("force");
  const bool sequence = !args.flag_set("no-sequence");
  if (!sequence && !args.has("video")) fail_input("--no-sequence", "needs --video, or nothing would be written");

  const fs::path input = args.pos("INPUT");
  const fs::path config_path = args.pos("CONFIG.json");
  Input in = load_input(input);
  AnimateConfig config = read_animate_config(config_path);
  match_layers(in, config, input, config_path);
  const std::size_t nl = in.layers.size();
  const int width = in.layers.front().pattern.width, height = in.layers.front().pattern.height;
  check_render_memory(width, height, kAnimateBytesPerPixel * nl, input.string() + ": the pattern's size");
  for (std::size_t k = 0; k < nl; ++k)
    if (!config.layers[k].guide && !in.layers[k].guide_path.empty()) config.layers[k].guide = fs::path(in.layers[k].guide_path);
  if (args.has("threads")) {
    const long long t = args.get_int("threads", 0);
    if (t < 0 || t > 1024) fail_input("--threads", std::to_string(t) + ": must be in [0, 1024] (0: every core)");
    config.threads = static_cast<int>(t);
  }
  if (args.has("guide")) {
    if (config.layered) fail_input("--guide", "a layered scene takes each layer's guide from its config or its run");
    config.layers.front().guide = fs::path(args.get("guide"));
  }
  const double fps = config.layers.front().animation.fps;
  bool loop = true;
  for (const auto& l : config.layers) {
    if (l.animation.fps != fps)
      fail_input(l.source, "/animation/fps = " + quote_number(l.animation.fps) + ": every layer must run at the first's " +
                               quote_number(fps) + " fps");
    if (l.animation.loop && frames > kMaxLoopFrames)
      fail_input("--frames", std::to_string(frames) + ": a looping motion (" + l.source + ": /animation/loop, true by default) "
                 "repeats after the sequence, at most " + std::to_string(kMaxLoopFrames) + " frames; add \"loop\": false for a longer one");
    loop = loop && l.animation.loop;
  }

  VideoSettings video_settings;
  std::optional<fs::path> video_path;
  if (args.has("video")) {
    video_path = args.get("video");
    // A video inside DIR is fine before DIR exists: DIR is created (and proved writable) below.
    std::error_code vec;
    const bool in_new_dir = fs::absolute(*video_path).parent_path().lexically_normal() ==
                                fs::absolute(dir).lexically_normal() &&
                            !fs::exists(dir, vec);
    if (!in_new_dir) check_output_path(*video_path, force);
    video_settings.width = width;
    video_settings.height = height;
    video_settings.fps = fps;
    video_settings.preset = config.frames.preset;
    video_settings.crf = config.frames.crf;
    video_settings.ffmpeg = args.get("ffmpeg", "ffmpeg");
    if (find_program(video_settings.ffmpeg).empty())
      fail_input("--video", "no '" + video_settings.ffmpeg + "' program on PATH (install ffmpeg, or leave out --video)");
  }
  FrameWriter writer({dir, config.frames.name, config.frames.extension(), config.frames.start_number});
  const fs::path record_path = dir / "animation.h5";
  const bool any_guide = std::any_of(config.layers.begin(), config.layers.end(), [](const auto& l) { return l.guide.has_value(); });
  std::error_code ec;
  if (!force) {
    if (sequence && fs::exists(writer.path_for(0), ec))
      fail_input(writer.path_for(0).string(), "already exists (use --force to overwrite)");
    if (any_guide && fs::exists(record_path, ec)) fail_input(record_path.string(), "already exists (use --force to overwrite)");
  }

  std::vector<fs::path> inputs = {input, config_path};
  for (std::size_t k = 0; k < nl; ++k) {
    const auto spec_inputs = pattern_inputs(input, in.layers[k].pattern);
    inputs.insert(inputs.end(), spec_inputs.begin() + 1, spec_inputs.end());
    if (config.layers[k].guide) inputs.push_back(*config.layers[k].guide);
    if (config.layers[k].blur) inputs.push_back(config.layers[k].blur->filter_image);
  }
  std::vector<fs::path> outputs = {record_path};
  if (video_path) outputs.push_back(*video_path);
  for (const fs::path& f : inputs)
    if (const long long k = writer.index_of(f); sequence && k >= 0 && k < frames) outputs.push_back(writer.path_for(k));
  refuse_outputs_over_inputs(outputs, inputs);
  for (const fs::path& p : {record_path, writer.path_for(0)})  // the others go through check_output_path
    if (const std::string problem = replace_problem(p); !problem.empty()) fail_output(p.string(), problem);

  // Everything a layer needs is loaded and checked before anything is written: an oversized or
  // unreadable filter image is an input error. Each blur's kernel spectrum is computed here once.
  std::vector<ShapeSet> shapes(nl);
  std::vector<std::optional<MeanAbsDifference>> fidelity(nl);
  std::vector<std::optional<SoftShadowBlur>> blur(nl);
  AnimationJob job;
  for (std::size_t k = 0; k < nl; ++k) {
    AnimateLayerConfig& lc = config.layers[k];
    Pattern& pattern = in.layers[k].pattern;
    shapes[k] = load_shapes_of(pattern.shapes, in.is_run ? input.string() + " /pattern" : input.string());
    if (lc.guide) fidelity[k].emplace(load_guide(*lc.guide, width, height, lc.guide_options), shapes[k]);
    AnimationLayer layer;
    layer.pattern = &pattern;
    layer.shapes = &shapes[k];
    layer.motion = lc.animation;
    layer.style = lc.frames.style;
    layer.fidelity = fidelity[k] ? &*fidelity[k] : nullptr;
    apply_colors(pattern, lc.frames, lc.seed);
    if (lc.blur) {
      blur[k].emplace(*lc.blur, width, height, layer_blur_channels(layer, k));
      if (!blur[k]->is_identity()) layer.blur = &*blur[k];
    }
    job.layers.push_back(layer);
  }
  prepare_output_folder(dir);  // the last check, and the first thing written
  warn_unfinished(input, in.layers, in.unfinished, "animating");

  std::optional<tbb::global_control> threads;
  if (config.threads > 0) threads.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(config.threads));

  std::vector<double> z_static(nl, 0.0);
  double z_static_mean = 0.0;
  int with_guide = 0;
  for (std::size_t k = 0; k < nl; ++k) {
    if (!fidelity[k]) continue;
    z_static[k] = fidelity[k]->evaluate(in.layers[k].pattern);
    z_static_mean += z_static[k];
    ++with_guide;
  }
  if (with_guide > 0) z_static_mean /= with_guide;

  std::unique_ptr<VideoWriter> video;
  if (video_path) video = std::make_unique<VideoWriter>(*video_path, video_settings);

  stop_flag().store(false);
  install_stop_signals();  // shared with optimize: one flag, the second signal kills
  ProgressLine progress("frame", frames);
  job.frames = frames;
  job.sequence = sequence ? &writer : nullptr;
  job.video = video.get();
  job.stop_requested = [] { return stop_flag().load(std::memory_order_relaxed); };
  job.progress = [&](long long done) { progress.update(done); };
  const Activity animating("animating " + input.string());
  const AnimationResult result = run_animation(job);
  progress.finish();
  if (video) video->finish();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);

  if (with_guide > 0) {
    const AnimationRecord record = [&] {
      AnimationRecord r{result.z, {}, z_static_mean, fps, config.layers.front().animation.seed, result.stopped,
                        config.text, fs::absolute(input).string(), loop};
      if (config.layered)
        for (std::size_t k = 0; k < nl; ++k)
          if (fidelity[k]) r.layers.push_back(LayerFidelity{in.layers[k].name, result.layer_z[k], z_static[k]});
      return r;
    }();
    write_animation_file(record_path, record);  // the input, run file or pattern, is only read
  }

  if (result.stopped) std::printf("stopped after %lld frames\n", result.frames);
  std::size_t instances = 0;
  for (const auto& l : in.layers) instances += l.pattern.instances.size();
  std::printf("animated %lld frames (%dx%d, %zu instances%s, %.6g fps)\n", result.frames, width, height, instances,
              config.layered ? (" in " + std::to_string(nl) + (nl == 1 ? " layer" : " layers")).c_str() : "", fps);
  if (sequence) std::printf("frames: %s (from %d)\n", writer.printf_pattern().c_str(), config.frames.start_number);
  if (video_path) std::printf("video: %s\n", video_path->c_str());
  if (with_guide > 0) {
    double lo = 1.0, hi = 0.0;
    for (double z : result.z) lo = std::min(lo, z), hi = std::max(hi, z);
    std::printf("fidelity: z static %.6f, frames %.6f..%.6f%s -> %s\n", z_static_mean, lo, hi,
                config.layered ? " (means over the layers)" : "", record_path.c_str());
  }
  if (sequence) {
    // The same conversion and tags as --video; EXR frames are linear, so they are encoded to sRGB first.
    std::printf("rebuild the video from the frames with:\n  ffmpeg -framerate %.6g -start_number %d %s-i %s "
                "-vf scale=out_color_matrix=bt709:out_range=tv:flags=accurate_rnd+full_chroma_int,format=yuv420p "
                "-c:v libx264 -preset %s -crf %d -pix_fmt yuv420p -color_primaries bt709 -color_trc bt709 "
                "-colorspace bt709 -color_range tv %s\n",
                fps, config.frames.start_number, config.frames.format == "exr" ? "-apply_trc iec61966_2_1 " : "",
                ffmpeg_hint_quote(not_an_option(writer.printf_pattern())).c_str(), config.frames.preset.c_str(), config.frames.crf,
                ffmpeg_hint_quote(not_an_option(video_path ? video_path->string() : (dir / "animation.mp4").string())).c_str());
  }
  return 0;
}

}  // namespace lp::cli
