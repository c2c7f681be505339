// lightplan animate: sways an optimized pattern (paper section 4.2) and writes frames, video
// and the per-frame fidelity (app/jobs/animate_job.h, which the studio shares). Every input is
// checked before anything is written; Ctrl-C (or
// SIGTERM) finishes the frames in flight, closes the video properly and exits 0 with
// "stopped after N frames" (the outputs are whole and usable, so it is not a failure); a second
// Ctrl-C kills at once.
#include <csignal>
#include <cstdio>

#include <algorithm>
#include <memory>
#include <optional>

#include <tbb/global_control.h>

#include "app/jobs/animate_config.h"
#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "app/cli/progress_line.h"
#include "app/cli/stderr_warnings.h"
#include "app/jobs/animate_job.h"
#include "framework/core/error.h"
#include "framework/core/memory_budget.h"
#include "framework/optimize/stop.h"

namespace lp::cli {

namespace fs = std::filesystem;

namespace {

std::string ffmpeg_hint_quote(const std::string& s) {
  if (s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./%=:,+") ==
      std::string::npos)
    return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// A path for the printed ffmpeg command that ffmpeg cannot take for an option ("-x.mp4").
std::string not_an_option(const std::string& path) { return path.rfind('-', 0) == 0 ? "./" + path : path; }

void declare_animate_options(Args& args) {
  args.positional("INPUT", "the pattern file (PATTERN.json) or the optimizer's run file (RUN.h5)");
  args.positional("CONFIG.json",
                  "the config: its \"animation\", \"frames\" and \"blur\" blocks, \"seed\", \"threads\", \"guide\",\n"
                  "and \"layers\" for a layered run (each layer moves, looks and blurs by its own blocks);\n"
                  "leave it out for the defaults",
                  false);
  args.option("frames", "N", "number of frames to write");
  args.option("output", "DIR", "output folder (created if missing)");
  args.option("video", "OUT.mp4", "also encode an H.264 MP4 (yuv420p) with ffmpeg");
  args.flag("no-sequence", "write no image files (only the video and animation.h5)");
  args.option("guide", "G", "guide image for per-frame z (overrides the config's guide)");
  args.option("threads", "N", "worker threads (overrides the config; 0: all cores)");
  args.option("ffmpeg", "PROGRAM", "the ffmpeg program to run", "ffmpeg");
  args.flag("force", "overwrite existing frames, video and animation.h5");
}

// The flags as the job's request, each refused by name before anything is read.
jobs::AnimateRequest animate_request(const Args& args) {
  if (!args.has("frames")) fail_input("animate", "missing --frames N (see 'lightplan animate --help')");
  const long long frames = args.get_int("frames", 0);
  if (frames < 1 || frames > 1'000'000'000)
    fail_input("--frames", std::to_string(frames) + ": must be a frame count >= 1");
  if (!args.has("output")) fail_input("animate", "missing -o DIR (see 'lightplan animate --help')");
  const bool sequence = !args.flag_set("no-sequence");
  if (!sequence && !args.has("video")) fail_input("--no-sequence", "needs --video, or nothing would be written");

  jobs::AnimateRequest request;
  request.input = args.pos("INPUT");
  request.config = args.pos("CONFIG.json");
  if (request.config.empty()) request.config_doc = Json::object();  // the defaults
  request.frames = frames;
  request.dir = fs::path(args.get("output"));
  if (args.has("video")) request.video = fs::path(args.get("video"));
  request.sequence = sequence;
  if (args.has("guide")) request.guide = fs::path(args.get("guide"));
  if (args.has("threads")) {
    const long long t = args.get_int("threads", 0);
    if (t < 0 || t > 1024) fail_input("--threads", std::to_string(t) + ": must be in [0, 1024] (0: every core)");
    request.threads = static_cast<int>(t);
  }
  request.ffmpeg = args.get("ffmpeg", "ffmpeg");
  request.force = args.flag_set("force");
  request.warn = warn_on_stderr;
  return request;
}

// Runs the job with a progress line; Ctrl-C or SIGTERM ends it after the frames in flight.
AnimationResult animate_with_progress(jobs::PreparedAnimation& p) {
  std::optional<tbb::global_control> threads;
  if (p.config.threads > 0)
    threads.emplace(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(p.config.threads));
  stop_flag().store(false);
  install_stop_signals();  // shared with optimize: one flag, the second signal kills
  ProgressLine progress("frame", p.request.frames);
  jobs::AnimateHooks hooks;
  hooks.stop_requested = [] { return stop_flag().load(std::memory_order_relaxed); };
  hooks.progress = [&](long long done) { progress.update(done); };
  const Activity animating("animating " + p.request.input.string());
  AnimationResult result = jobs::run_animation_job(p, hooks);
  progress.finish();
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  return result;
}

// The frames' z against the guide and the visible motion, over the whole sequence.
void print_fidelity(const jobs::PreparedAnimation& p, const AnimationResult& result) {
  double lo = 1.0, hi = 0.0, mean = 0.0, moved = 0.0;
  std::size_t pairs = 0;
  for (double z : result.z) lo = std::min(lo, z), hi = std::max(hi, z), mean += z;
  for (double m : result.motion)
    if (m == m) moved += m, ++pairs;  // NaN: frame 0 of a sequence that does not loop
  if (!result.z.empty()) mean /= static_cast<double>(result.z.size());
  char bound[96] = "";  // mean_abs on one layer, a finished loop
  if (result.z_flicker_bound)
    std::snprintf(bound, sizeof bound, "; with this motion mean z >= %.6f (z_LB %.6f + flicker / 2)",
                  *result.z_flicker_bound, p.fidelity.front()->lower_bound());
  std::printf("fidelity: z static %.6f, frames mean %.6f, worst %.6f (best %.6f)%s; visible motion %.4f%s -> %s\n",
              p.z_static_mean, mean, hi, lo, p.config.layered ? " (means over the layers)" : "",
              pairs ? moved / static_cast<double>(pairs) : 0.0, bound, p.record_path.c_str());
}

// The same conversion and tags as --video; EXR frames are linear, so they are encoded to sRGB first.
void print_rebuild_command(const jobs::PreparedAnimation& p) {
  const AnimateConfig& config = p.config;
  const std::optional<fs::path>& video_path = p.request.video;
  std::printf(
      "rebuild the video from the frames with:\n  ffmpeg -framerate %.6g -start_number %d %s-i %s "
      "-vf scale=out_color_matrix=bt709:out_range=tv:flags=accurate_rnd+full_chroma_int,format=yuv420p "
      "-c:v libx264 -preset %s -crf %d -pix_fmt yuv420p -color_primaries bt709 -color_trc bt709 "
      "-colorspace bt709 -color_range tv %s\n",
      p.fps, config.frames.start_number, config.frames.format == "exr" ? "-apply_trc iec61966_2_1 " : "",
      ffmpeg_hint_quote(not_an_option(p.writer->printf_pattern())).c_str(), config.frames.preset.c_str(),
      config.frames.crf,
      ffmpeg_hint_quote(not_an_option(video_path ? video_path->string() : (p.request.dir / "animation.mp4").string()))
          .c_str());
}

void print_animation_summary(const jobs::PreparedAnimation& p, const AnimationResult& result) {
  const std::size_t nl = p.in.layers.size();
  if (result.stopped) std::printf("stopped after %lld frames\n", result.frames);
  std::size_t instances = 0;
  for (const auto& l : p.in.layers) instances += l.pattern.instances.size();
  std::printf("animated %lld frames (%dx%d, %zu instances%s, %.6g fps)\n", result.frames, p.width, p.height, instances,
              p.config.layered ? (" in " + std::to_string(nl) + (nl == 1 ? " layer" : " layers")).c_str() : "", p.fps);
  if (p.request.sequence)
    std::printf("frames: %s (from %d)\n", p.writer->printf_pattern().c_str(), p.config.frames.start_number);
  if (p.request.video) std::printf("video: %s\n", p.request.video->c_str());
  if (p.with_guide > 0) print_fidelity(p, result);
  if (p.request.sequence) print_rebuild_command(p);
}

}  // namespace

int cmd_animate(int argc, char** argv, int first) {
  Args args("animate", "lightplan animate (RUN.h5 | PATTERN.json) [CONFIG.json] --frames N -o DIR [--video OUT.mp4]",
            "Animates a pattern with harmonic motion driven by 1/f^beta excitations: groups found by fuzzy C-means\n"
            "sway along the wind, each instance turns and shifts on its own. Writes DIR/name.%04d.png (or .exr,\n"
            ".tif; see the config's \"frames\" block), optionally an H.264 MP4 through the ffmpeg program, and\n"
            "DIR/animation.h5 with every frame's z against the guide. Ctrl-C stops after the current frame and\n"
            "still closes the video properly. 'lightplan options animation frames blur' lists the config's keys.");
  declare_animate_options(args);
  if (!args.parse(argc, argv, first)) return 0;
  const std::unique_ptr<jobs::PreparedAnimation> prepared = jobs::prepare_animation(animate_request(args));
  const AnimationResult result = animate_with_progress(*prepared);
  print_animation_summary(*prepared, result);
  return 0;
}

}  // namespace lp::cli
