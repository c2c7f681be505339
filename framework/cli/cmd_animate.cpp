// lightplan animate: sways an optimized pattern (paper section 4.2) and writes frames, video
// and the per-frame fidelity. Every input is checked before anything is written; Ctrl-C (or
// SIGTERM) finishes the frames in flight, closes the video properly and exits 0 with
// "stopped after N frames" (the outputs are whole and usable, so it is not a failure); a second
// Ctrl-C kills at once.
#include <csignal>
#include <cstdio>

#include <atomic>
#include <memory>
#include <optional>

#include <tbb/global_control.h>

#include "framework/animate/animation_file.h"
#include "framework/animate/animator.h"
#include "framework/animate/run_input.h"
#include "framework/cli/animate_config.h"
#include "framework/cli/args.h"
#include "framework/cli/commands.h"
#include "framework/cli/progress_line.h"
#include "framework/core/error.h"
#include "framework/core/output_file.h"
#include "framework/image/guide.h"
#include "framework/optimize/stop.h"
#include "framework/pattern/pattern_io.h"
#include "framework/track/run_pattern.h"

namespace lp::cli {

namespace fs = std::filesystem;

namespace {

std::string shell_quote(const std::string& s) {
  if (s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./%=:,+") == std::string::npos)
    return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

struct Input {
  Pattern pattern;
  bool is_run = false;
  std::string run_guide;  // the guide the run was optimized against
};

Input load_input(const fs::path& path) {
  Input in;
  if (path.extension() == ".h5" || path.extension() == ".hdf5" || is_hdf5_file(path)) {
    in.pattern = load_run_pattern(path);
    in.run_guide = run_guide_path(path);
    in.is_run = true;
  } else {
    in.pattern = load_pattern(path);
  }
  return in;
}

}  // namespace

int cmd_animate(int argc, char** argv, int first) {
  Args args("animate", "lightplan animate (RUN.h5 | PATTERN.json) CONFIG.json --frames N -o DIR [--video OUT.mp4]",
            "Animates a pattern with harmonic motion driven by 1/f^beta excitations: groups found by fuzzy C-means\n"
            "sway along the wind, each instance turns and shifts on its own. Writes DIR/name.%04d.png (or .exr,\n"
            ".tif; see the config's \"frames\" block), optionally an H.264 MP4 through the ffmpeg program, and\n"
            "DIR/animation.h5 with every frame's z against the guide. Ctrl-C stops after the current frame and\n"
            "still closes the video properly.");
  args.positional("INPUT", "the pattern file (PATTERN.json) or the optimizer's run file (RUN.h5)");
  args.positional("CONFIG.json", "the config: its \"animation\", \"frames\" and \"blur\" blocks, \"seed\", \"threads\", \"guide\"");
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
  Input in = load_input(input);
  Pattern& pattern = in.pattern;
  AnimateConfig config = read_animate_config(args.pos("CONFIG.json"));
  if (!config.guide && !in.run_guide.empty()) config.guide = fs::path(in.run_guide);
  if (args.has("threads")) {
    const long long t = args.get_int("threads", 0);
    if (t < 0 || t > 4096) fail_input("--threads", std::to_string(t) + ": must be in [0, 4096]");
    config.threads = static_cast<int>(t);
  }
  if (args.has("guide")) config.guide = fs::path(args.get("guide"));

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
    video_settings.width = pattern.width;
    video_settings.height = pattern.height;
    video_settings.fps = config.animation.fps;
    video_settings.preset = config.frames.preset;
    video_settings.crf = config.frames.crf;
    video_settings.ffmpeg = args.get("ffmpeg", "ffmpeg");
    if (find_program(video_settings.ffmpeg).empty())
      fail_input("--video", "no '" + video_settings.ffmpeg + "' program on PATH (install ffmpeg, or leave out --video)");
  }
  FrameWriter writer({dir, config.frames.name, config.frames.extension(), config.frames.start_number});
  const fs::path record_path = dir / "animation.h5";
  std::error_code ec;
  if (!force) {
    if (sequence && fs::exists(writer.path_for(0), ec))
      fail_input(writer.path_for(0).string(), "already exists (use --force to overwrite)");
    if (config.guide && fs::exists(record_path, ec)) fail_input(record_path.string(), "already exists (use --force to overwrite)");
    if (config.guide && in.is_run && run_has_animation(input))
      fail_input(input.string(), "already holds an /animation group (use --force to replace it)");
  }

  const ShapeSet shapes = load_shapes(pattern.shapes);
  for (const auto& s : shapes)
    for (const auto& w : s->warnings) std::fprintf(stderr, "lightplan: warning: %s\n", w.c_str());
  std::optional<MeanAbsDifference> fidelity;
  if (config.guide) fidelity.emplace(load_guide(*config.guide, pattern.width, pattern.height, config.guide_options), shapes);
  // Built before anything is written: an oversized or unreadable filter image is an input error.
  // The kernel's spectrum is computed here once, for every frame.
  std::optional<SoftShadowBlur> blur;
  if (config.blur) blur.emplace(*config.blur, pattern.width, pattern.height, 3);
  prepare_output_folder(dir);  // the last check, and the first thing written

  std::optional<tbb::global_control> threads;
  if (config.threads > 0) threads.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(config.threads));

  apply_colors(pattern, config.frames, config.seed);
  double z_static = 0.0;
  if (fidelity) {
    Scratch scratch;
    z_static = fidelity->evaluate(pattern, scratch);
  }

  std::unique_ptr<VideoWriter> video;
  if (video_path) video = std::make_unique<VideoWriter>(*video_path, video_settings);

  stop_flag().store(false);
  install_stop_signals();  // shared with optimize: one flag, the second signal kills
  ProgressLine progress("frame", frames);
  AnimationJob job;
  job.pattern = &pattern;
  job.shapes = &shapes;
  job.motion = config.animation;
  job.style = config.frames.style;
  job.frames = frames;
  job.sequence = sequence ? &writer : nullptr;
  job.video = video.get();
  job.fidelity = fidelity ? &*fidelity : nullptr;
  job.blur = blur && !blur->is_identity() ? &*blur : nullptr;
  job.stop_requested = [] { return stop_flag().load(std::memory_order_relaxed); };
  job.progress = [&](long long done) { progress.update(done); };
  const AnimationResult result = run_animation(job);
  progress.finish();
  if (video) video->finish();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);

  if (fidelity) {
    AnimationRecord record{result.z, z_static, config.animation.fps, config.animation.seed, result.stopped, config.text,
                           fs::absolute(input).string()};
    write_animation_file(record_path, record);
    if (in.is_run) add_animation_to_run(input, record);
  }

  if (result.stopped) std::printf("stopped after %lld frames\n", result.frames);
  std::printf("animated %lld frames (%dx%d, %zu instances, %.6g fps)\n", result.frames, pattern.width, pattern.height,
              pattern.instances.size(), config.animation.fps);
  if (sequence) std::printf("frames: %s (from %d)\n", writer.printf_pattern().c_str(), config.frames.start_number);
  if (video_path) std::printf("video: %s\n", video_path->c_str());
  if (fidelity) {
    double lo = 1.0, hi = 0.0;
    for (double z : result.z) lo = std::min(lo, z), hi = std::max(hi, z);
    std::printf("fidelity: z static %.6f, frames %.6f..%.6f -> %s%s%s\n", z_static, lo, hi, record_path.c_str(),
                in.is_run ? " and /animation in " : "", in.is_run ? input.c_str() : "");
  }
  if (sequence) {
    std::printf("rebuild the video from the frames with:\n  ffmpeg -framerate %.6g -start_number %d -i %s -c:v libx264 "
                "-preset %s -crf %d -pix_fmt yuv420p %s\n",
                config.animation.fps, config.frames.start_number, shell_quote(writer.printf_pattern()).c_str(),
                config.frames.preset.c_str(), config.frames.crf,
                shell_quote(video_path ? video_path->string() : (dir / "animation.mp4").string()).c_str());
  }
  return 0;
}

}  // namespace lp::cli
