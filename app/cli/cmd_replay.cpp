// lightplan replay: a run's reference snapshots (what the optimizer accepted, as it went) as a
// short video of the convergence. The run file is only read; every input is checked before the
// video is started.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "app/cli/common_options.h"
#include "app/cli/stderr_warnings.h"
#include "app/jobs/shapes_of.h"
#include "framework/core/error.h"
#include "framework/core/memory_budget.h"
#include "framework/core/output_file.h"
#include "framework/core/temporaries.h"
#include "framework/pattern/pattern_io.h"
#include "framework/post/composite.h"
#include "framework/post/video_writer.h"
#include "framework/render/frame_renderer.h"
#include "framework/render/linear_light.h"
#include "framework/render/shape_loader.h"
#include "framework/track/run_snapshots.h"

namespace lp::cli {

namespace fs = std::filesystem;

namespace {

// Draws the layers below, then `pattern` over them, in linear light.
class ReplayRenderer {
 public:
  ReplayRenderer(const std::vector<RunLayer>& below, const std::vector<ShapeSet>& below_shapes) {
    for (std::size_t k = 0; k < below.size(); ++k) {
      Pattern p = below[k].pattern;
      to_linear_light(p);
      below_.push_back(std::move(p));
      below_shapes_.push_back(&below_shapes[k]);
    }
  }
  const Image& frame(Pattern pattern, const ShapeSet& shapes, const std::vector<Pattern>& finished_before,
                     const std::vector<const ShapeSet*>& finished_shapes) {
    to_linear_light(pattern);
    std::vector<const Pattern*> order;
    std::vector<const ShapeSet*> order_shapes;
    for (std::size_t k = 0; k < below_.size(); ++k)
      order.push_back(&below_[k]), order_shapes.push_back(below_shapes_[k]);
    for (std::size_t k = 0; k < finished_before.size(); ++k)
      order.push_back(&finished_before[k]), order_shapes.push_back(finished_shapes[k]);
    order.push_back(&pattern);
    order_shapes.push_back(&shapes);
    const FrameStyle style;
    renderer_.render(*order.front(), *order_shapes.front(), style, frame_);
    for (std::size_t k = 1; k < order.size(); ++k) {
      renderer_.render_premultiplied(*order[k], *order_shapes[k], style, layer_);
      composite_premultiplied(frame_, layer_, Blend::Over);
    }
    return frame_;
  }

 private:
  std::vector<Pattern> below_;
  std::vector<const ShapeSet*> below_shapes_;
  FrameRenderer renderer_;
  Image frame_, layer_;
};

// Refuses a clip whose frames and encoding would pass the memory budget: a run file's pattern
// may say 16384x16384, which took 4 GB before ffmpeg refused the size.
void check_replay_memory(const VideoSettings& settings, long long frames, const std::string& where) {
  const double pixels = static_cast<double>(settings.width) * static_cast<double>(settings.height);
  const double ours = pixels * static_cast<double>(kReplayBytesPerPixel);
  const double total = ours + static_cast<double>(video_encoder_bytes(settings, frames));
  const std::uint64_t bytes = total >= 1.8e19 ? ~std::uint64_t{0} : static_cast<std::uint64_t>(total);
  check_memory(bytes, where,
               std::to_string(settings.width) + "x" + std::to_string(settings.height) + " pixels in " +
                   std::to_string(frames) + " frames need",
               std::string("to replay as ") + (settings.format == VideoFormat::Gif ? "GIF" : "MP4"));
}

}  // namespace

int cmd_replay(int argc, char** argv, int first) {
  Args args("replay", "lightplan replay RUN.h5 -o OUT.mp4|OUT.gif [options]",
            "Turns the reference snapshots a run recorded (track.pattern_every) into a short video of the\n"
            "convergence: one frame per snapshot, coloured as its instances are, then the final pattern held.\n"
            "A layered run plays its layers one after another, each over the finished layers below it.\n"
            "Formats: .mp4 (H.264, BT.709, as animate's videos) or .gif (one palette for the whole clip).");
  args.positional("RUN.h5", "the optimizer's run file");
  args.option("output", "OUT", "the video to write: .mp4 or .gif");
  args.option("layer", "NAME", "replay only this layer of a layered run (its name or index)");
  args.option("fps", "F", "frames per second", "12");
  args.option("hold", "S", "seconds the final pattern is held at the end", "1");
  args.option("ffmpeg", "PROGRAM", "the ffmpeg program to run", "ffmpeg");
  args.flag("force", "overwrite OUT if it exists");
  if (!args.parse(argc, argv, first)) return 0;
  if (!args.has("output")) fail_input("replay", "missing -o OUT.mp4 (see 'lightplan replay --help')");
  const fs::path out = args.get("output");
  VideoSettings settings;
  if (out.extension() == ".gif") settings.format = VideoFormat::Gif;
  else if (out.extension() != ".mp4")
    fail_input(out.string(), "unknown video format '" + out.extension().string() + "' (expected .mp4 or .gif)");
  settings.fps = args.get_double("fps", 12.0);
  if (!(settings.fps > 0.0 && settings.fps <= 120.0))
    fail_input("--fps", quote_number(settings.fps) + ": must be in (0, 120]");
  const double hold = args.get_double("hold", 1.0);
  if (!(hold >= 0.0 && hold <= 60.0)) fail_input("--hold", quote_number(hold) + ": must be in [0, 60] seconds");
  settings.ffmpeg = args.get("ffmpeg", "ffmpeg");
  check_output_path(out, args.flag_set("force"));
  refuse_outputs_over_inputs({out}, {args.pos("RUN.h5")});  // before the run is read; its shape files below
  if (find_program(settings.ffmpeg).empty())
    fail_input("--ffmpeg", "no '" + settings.ffmpeg + "' program on PATH (install ffmpeg)");

  const RunSnapshots run(args.pos("RUN.h5"), args.get("layer", ""));
  std::vector<std::filesystem::path> inputs;
  for (const auto& l : run.layers()) {
    const auto files = pattern_inputs(args.pos("RUN.h5"), l.final.pattern);
    inputs.insert(inputs.end(), files.begin() + 1, files.end());
  }
  refuse_outputs_over_inputs({out}, inputs);
  const std::string where = args.pos("RUN.h5") + " /pattern";
  std::vector<ShapeSet> below_shapes, shapes;
  for (const RunLayer& l : run.below()) below_shapes.push_back(load_shapes_of(l.pattern.shapes, where, warn_on_stderr));
  for (const auto& l : run.layers()) shapes.push_back(load_shapes_of(l.final.pattern.shapes, where, warn_on_stderr));
  const Pattern& first_final = run.layers().front().final.pattern;
  settings.width = first_final.width;
  settings.height = first_final.height;
  const long long held = std::max(1LL, static_cast<long long>(std::lround(hold * settings.fps)));
  check_replay_memory(settings, static_cast<long long>(run.snapshots()) + held, where);
  clean_temporaries_on_signals();  // no graceful stop: a signal ends it, its video and ffmpeg gone

  ReplayRenderer renderer(run.below(), below_shapes);
  std::vector<std::uint8_t> rgb;
  make_output_folders({out});
  VideoWriter video(out, settings);
  std::vector<Pattern> finished;
  std::vector<const ShapeSet*> finished_shapes;
  for (std::size_t k = 0; k < run.layers().size(); ++k) {
    const auto& layer = run.layers()[k];
    for (std::size_t j = 0; j < layer.iteration.size(); ++j) {
      to_rgb8(renderer.frame(run.read(k, j), shapes[k], finished, finished_shapes), rgb);
      video.write(rgb.data());
    }
    Pattern done = layer.final.pattern;
    to_linear_light(done);
    finished.push_back(std::move(done));
    finished_shapes.push_back(&shapes[k]);
  }
  // The final pattern, held: the last layer's final over the others.
  finished.pop_back();
  finished_shapes.pop_back();
  to_rgb8(renderer.frame(run.layers().back().final.pattern, shapes.back(), finished, finished_shapes), rgb);
  for (long long f = 0; f < held; ++f) video.write(rgb.data());
  video.finish();
  std::printf("wrote %s (%zu snapshots, %lld frames at %s fps, %dx%d)\n", out.c_str(), run.snapshots(), video.frames(),
              quote_number(settings.fps).c_str(), settings.width, settings.height);
  return 0;
}

}  // namespace lp::cli
