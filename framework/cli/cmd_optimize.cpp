// lightplan optimize: the paper's Section 4.1 from the command line.
//
// Outputs, for -o run.h5: run.h5 (the run file, docs/run-file-format.md), run.pattern.json (the
// best pattern), run.png (its render) and run.preview.png (the reference while it runs).
// run.h5 is written in place rather than under a temporary name: a reader can follow it live
// (SWMR) at the name it was given, and a killed run leaves a readable file where the user looks
// for it (its status stays "running"). So it is never overwritten without --force, and every
// input is checked before it is created. The JSON and PNG outputs are atomic as usual.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include <tbb/global_control.h>
#include <tbb/info.h>

#include "framework/cli/args.h"
#include "framework/cli/commands.h"
#include "framework/core/error.h"
#include "framework/core/output_file.h"
#include "framework/image/image_io.h"
#include "framework/objective/mean_abs_difference.h"
#include "framework/optimize/config.h"
#include "framework/optimize/stop.h"
#include "framework/pattern/pattern_io.h"
#include "framework/render/frame_renderer.h"
#include "framework/track/hdf5_recorder.h"
#include "framework/track/preview_observer.h"
#include "framework/track/progress_observer.h"
#include "framework/track/run_metadata.h"
#include "strategies/registry.h"

namespace lp::cli {

namespace fs = std::filesystem;

namespace {

std::string absolute_spec(const std::string& spec) {
  if (spec.rfind("builtin:", 0) == 0 || spec.empty()) return spec;
  return fs::absolute(spec).lexically_normal().string();
}

// The dedicated flags, written into the config so they are validated like the file's own keys.
void apply_flags(const Args& args, Json& doc) {
  for (const auto& s : args.all("set")) apply_override(doc, s);
  if (args.has("guide")) {
    if (doc.contains("guide") && doc["guide"].is_object()) doc["guide"]["path"] = absolute_spec(args.get("guide"));
    else doc["guide"] = absolute_spec(args.get("guide"));
  }
  if (args.has("shapes")) {
    Json list = Json::array();
    for (const auto& s : args.all("shapes")) list.push_back(absolute_spec(s));
    doc["shapes"] = list;
  }
  if (args.has("strategy")) {
    if (doc.contains("strategy") && doc["strategy"].is_array())
      fail_input("--strategy", "the config's \"strategy\" is a list of stages: name each stage's type there");
    if (!doc.contains("strategy") || !doc["strategy"].is_object()) doc["strategy"] = Json::object();
    doc["strategy"]["type"] = args.get("strategy");
  }
  auto stop = [&]() -> Json& {
    if (!doc.contains("stop") || !doc["stop"].is_object()) doc["stop"] = Json::object();
    return doc["stop"];
  };
  if (args.has("seed")) {
    const long long v = args.get_int("seed", 1);
    if (v < 0) fail_input("--seed", std::to_string(v) + ": must be >= 0");
    doc["seed"] = v;
  }
  if (args.has("threads")) {
    const long long v = args.get_int("threads", 0);
    if (v < 0 || v > 1024) fail_input("--threads", std::to_string(v) + ": must be in [0, 1024] (0: every core)");
    doc["threads"] = v;
  }
  if (args.has("max-seconds")) {
    const double v = args.get_double("max-seconds", 0);
    if (v < 0) fail_input("--max-seconds", quote_number(v) + ": must be >= 0 (0: no limit)");
    stop()["max_seconds"] = v;
  }
  if (args.has("max-iterations")) {
    const long long v = args.get_int("max-iterations", 0);
    if (v < 0) fail_input("--max-iterations", std::to_string(v) + ": must be >= 0 (0: no limit)");
    stop()["max_iterations"] = v;
  }
  if (args.has("size")) {
    const std::string s = args.get("size");
    int w = 0, h = 0;
    char tail = 0;
    if (std::sscanf(s.c_str(), "%dx%d%c", &w, &h, &tail) != 2 || w < 1 || h < 1 || w > 16384 || h > 16384)
      fail_input("--size", "'" + s + "' is not WxH with both in [1, 16384]");
    doc["size"] = {w, h};
  }
}

fs::path sibling(const fs::path& out, const std::string& suffix) {
  fs::path p = out;
  p.replace_extension();
  p += suffix;
  return p;
}

}  // namespace

int cmd_optimize(int argc, char** argv, int first) {
  Args args("optimize", "lightplan optimize CONFIG.json [--guide G] [--shapes S...] [options] -o RUN.h5",
            "Fills a guide image with instances of elemental shapes by the paper's stochastic optimization\n"
            "(cell heuristics, K candidates per iteration evaluated in parallel). Writes the run file RUN.h5\n"
            "(docs/run-file-format.md), the best pattern RUN.pattern.json and its render RUN.png; RUN.preview.png\n"
            "shows the current reference while it runs. Ctrl-C (SIGINT) or SIGTERM stops it cleanly.\n"
            "An empty config {} runs on the documented defaults (framework/optimize/config.h,\n"
            "strategies/cell_heuristic/cell_heuristic.cpp).");
  args.positional("CONFIG.json", "the run's config ({} for the defaults)");
  args.option("output", "RUN.h5", "the run file to write");
  args.option("guide", "G", "the guide image (overrides the config's guide path)");
  args.multi("shapes", "S", "elemental shapes: builtin:triangle|square|circle|leaf or .gltf/.glb files");
  args.option("strategy", "NAME", "the strategy type (overrides strategy.type)", kDefaultStrategy);
  args.option("seed", "N", "the run's seed", "1");
  args.option("threads", "N", "worker threads (0: every core)", "0");
  args.repeated("set", "KEY.PATH=VALUE", "override a config value (VALUE as JSON if it parses, else a string)");
  args.option("max-seconds", "S", "stop after S seconds (0: no limit)", "60");
  args.option("max-iterations", "N", "stop after N iterations (0: no limit)", "0");
  args.option("size", "WxH", "render size (default: the guide fitted within 512 pixels)");
  args.flag("force", "overwrite existing outputs");
  args.flag("quiet", "no progress line");
  if (!args.parse(argc, argv, first)) return 0;
  if (!args.has("output")) fail_input("optimize", "missing -o RUN.h5 (see 'lightplan optimize --help')");

  const fs::path config_path = args.pos("CONFIG.json");
  Json doc = parse_json_file(config_path);
  if (!doc.is_object()) fail_input(config_path.string(), "the document must be a JSON object");
  apply_flags(args, doc);
  RunConfig cfg = read_run_config(doc, config_path.string(), fs::absolute(config_path).parent_path());
  if (cfg.guide_path.empty())
    fail_input(cfg.source, "/guide: no guide image (give --guide G or \"guide\": \"plan.png\" in the config)");
  std::unique_ptr<Pipeline> strategy = make_pipeline(cfg.strategy, cfg.source, "/strategy");

  const bool force = args.flag_set("force");
  const fs::path out = args.get("output");
  const fs::path pattern_out = sibling(out, ".pattern.json"), render_out = sibling(out, ".png"),
                 preview_out = sibling(out, ".preview.png");
  check_output_path(out, force);
  check_output_path(pattern_out, force);
  check_output_path(render_out, force);
  if (cfg.track.preview) check_output_path(preview_out, true);

  if (cfg.width == 0) {
    const ImageSize native = probe_image_size(cfg.guide_path, cfg.guide.max_side);
    default_render_size(native.width, native.height, 512, cfg.width, cfg.height);
  }
  const Image guide = load_guide(cfg.guide_path, cfg.width, cfg.height, cfg.guide);
  const ShapeSet shapes = load_shapes(cfg.shapes);
  for (const auto& s : shapes)
    for (const auto& w : s->warnings) std::fprintf(stderr, "lightplan: warning: %s\n", w.c_str());

  const int threads = cfg.threads > 0 ? cfg.threads : tbb::info::default_concurrency();
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  MeanAbsDifference objective(guide, shapes);
  Pattern pattern;
  pattern.width = cfg.width;
  pattern.height = cfg.height;
  pattern.shapes = cfg.shapes;

  RunMetadata meta;
  meta.run_id = make_run_id();
  meta.strategy = strategy->name();
  meta.config_json = cfg.document.dump();
  meta.guide_path = cfg.guide_path.string();
  meta.guide_sha1 = file_sha1(cfg.guide_path);
  meta.host = host_name();
  meta.start_time = utc_now_iso8601();
  meta.seed = cfg.seed;
  meta.threads = threads;
  meta.candidates = strategy->candidates();
  meta.width = cfg.width;
  meta.height = cfg.height;
  meta.shapes = cfg.shapes;
  meta.layout = strategy->layout();

  Budget budget;
  budget.z0 = cfg.stop.z0;
  budget.max_seconds = cfg.stop.max_seconds;
  budget.max_iterations = cfg.stop.max_iterations;
  budget.max_evaluations = cfg.stop.max_evaluations;
  budget.interrupt = &stop_flag();

  if (force) {
    std::error_code ec;
    fs::remove(out, ec);
  }
  install_stop_signals();
  Hdf5Recorder recorder(out, meta, cfg.track, &shapes);
  const bool terminal = ::isatty(STDERR_FILENO) == 1;
  ProgressObserver progress(stderr, terminal, budget);
  std::optional<PreviewObserver> preview;
  Observers observers{&recorder};
  if (!args.flag_set("quiet")) observers.push_back(&progress);
  if (cfg.track.preview) {
    preview.emplace(preview_out, shapes, cfg.track.preview_every_s);
    observers.push_back(&*preview);
  }

  RunSummary summary;
  try {
    summary = strategy->run(Problem{objective, guide, shapes, cfg.seed}, pattern, budget, observers);
    save_pattern(pattern_out, pattern);
    FrameRenderer renderer;
    Image image;
    renderer.render(pattern, shapes, FrameStyle{}, image);
    write_image(render_out, image);
  } catch (const std::exception& e) {
    recorder.fail(e.what());
    throw;
  }
  std::printf("%s\nwrote %s, %s, %s\n", summary.brief().c_str(), out.c_str(), pattern_out.c_str(), render_out.c_str());
  return 0;
}

}  // namespace lp::cli
