// lightplan optimize: the paper's Section 4.1 from the command line.
//
// Outputs, for -o run.h5: run.h5 (the run file, docs/run-file-format.md), run.pattern.json (the
// best pattern), run.png (its render) and run.preview.png (the reference while it runs).
// run.h5 is written in place rather than under a temporary name: a reader can follow it live
// (SWMR) at the name it was given, and a killed run leaves a readable file where the user looks
// for it (its status stays "running"). So it is never overwritten without --force, and every
// input is checked before it is created. The JSON and PNG outputs are atomic as usual.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include <tbb/global_control.h>
#include <tbb/info.h>

#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "app/cli/common_options.h"
#include "framework/core/error.h"
#include "framework/core/memory_budget.h"
#include "framework/core/output_file.h"
#include "framework/core/scene_layers.h"
#include "framework/image/image_io.h"
#include "framework/objective/objective_registry.h"
#include "framework/optimize/config.h"
#include "framework/optimize/stop.h"
#include "framework/pattern/pattern_io.h"
#include "framework/render/frame_renderer.h"
#include "framework/render/shape_loader.h"
#include "framework/track/hdf5_recorder.h"
#include "framework/track/layered_run.h"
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
  if (args.has("seed")) doc["seed"] = parse_seed(args.get("seed"), "--seed");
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

struct Layer {
  std::string name;
  RunConfig cfg;
  std::unique_ptr<Pipeline> strategy;
  Image guide;
  ShapeSet shapes;
  std::unique_ptr<Objective> objective;
  Pattern pattern;
  fs::path pattern_out;
};

// Optimizes one layer (the whole run, for a config without layers) into `group` of the run file
// and writes its pattern file; an exception marks the layer's record failed and passes on.
RunSummary optimize_layer(Layer& l, const RunMetadata& meta, const fs::path& out, const std::string& group, bool quiet,
                          bool terminal, const fs::path& preview_out) {
  Budget budget = l.cfg.stop;
  budget.interrupt = &stop_flag();
  const Objective& objective = *l.objective;
  Hdf5Recorder recorder(out, meta, l.cfg.track, &l.shapes, group);
  ProgressObserver progress(stderr, terminal, budget);
  std::optional<PreviewObserver> preview;
  Observers observers{&recorder};
  if (!quiet) observers.push_back(&progress);
  if (l.cfg.track.preview) {
    preview.emplace(preview_out, l.shapes, l.cfg.track.preview_every_s);
    observers.push_back(&*preview);
  }
  try {
    RunSummary summary = l.strategy->run(Problem{objective, l.guide, l.shapes, l.cfg.seed}, l.pattern, budget, observers);
    save_pattern(l.pattern_out, l.pattern);
    return summary;
  } catch (const std::exception& e) {
    recorder.fail(e.what());
    throw;
  }
}

// The layers white on black, each over the ones before it: what the run found, at a glance.
Image render_layers(const std::vector<const Pattern*>& patterns, const std::vector<const ShapeSet*>& shapes, int width,
                    int height) {
  FrameRenderer renderer;
  Image image(width, height, 3), layer;
  for (std::size_t k = 0; k < patterns.size(); ++k) {
    renderer.coverage(*patterns[k], *shapes[k], FrameStyle{}.subsamples, layer);
    for (std::size_t i = 0; i < layer.pixel_count(); ++i)
      for (int c = 0; c < 3; ++c) image.data[3 * i + c] += layer.data[i] * (1.0f - image.data[3 * i + c]);
  }
  return image;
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
            "Fills a guide image with instances of elemental shapes by stochastic optimization: K candidates per\n"
            "iteration evaluated in parallel, by default local_search's one-instance moves (strategies/local_search);\n"
            "--strategy cell_heuristic runs the paper's optimizer exactly. Writes the run file RUN.h5\n"
            "(docs/run-file-format.md), the best pattern RUN.pattern.json and its render RUN.png; RUN.preview.png\n"
            "shows the current reference while it runs. Ctrl-C (SIGINT) or SIGTERM stops it cleanly.\n"
            "An empty config {} runs on the defaults; 'lightplan options' lists every key with its default,\n"
            "range and meaning ('lightplan options strategy' the strategies'). A config with \"layers\" (framework/core/scene_layers.h)\n"
            "optimizes each layer in turn into RUN.h5's /layers/<k> and writes RUN.<layer>.pattern.json per layer;\n"
            "the flags set the root config, which a layer's own keys override.");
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
  const bool layered = has_layers(doc);
  const std::vector<LayerConfig> layer_configs = expand_layers(doc, config_path.string());
  const fs::path base_dir = fs::absolute(config_path).parent_path();

  // Every layer's config, strategy, guide and shapes are read and checked before anything is written.
  std::vector<Layer> layers;
  for (const LayerConfig& lc : layer_configs) {
    Layer l;
    l.name = lc.name;
    l.cfg = read_run_config(lc.doc, lc.source, base_dir);
    if (l.cfg.guide_path.empty())
      fail_input(l.cfg.source, "/guide: no guide image (give --guide G or \"guide\": \"plan.png\" in the config)");
    l.strategy = make_pipeline(l.cfg.strategy, l.cfg.source, "/strategy");
    layers.push_back(std::move(l));
  }
  const RunConfig& scene = layers.front().cfg;  // size and threads are scene-wide

  const bool force = args.flag_set("force");
  const fs::path out = args.get("output");
  const fs::path render_out = sibling(out, ".png"), preview_out = sibling(out, ".preview.png");
  check_output_path(out, force);
  check_output_path(render_out, force);
  for (Layer& l : layers) {
    l.pattern_out = sibling(out, layered ? "." + l.name + ".pattern.json" : ".pattern.json");
    check_output_path(l.pattern_out, force);
  }
  if (std::any_of(layers.begin(), layers.end(), [](const Layer& l) { return l.cfg.track.preview; }))
    check_output_path(preview_out, true);
  std::vector<fs::path> outputs = {out, render_out, preview_out}, inputs = {config_path};
  for (const Layer& l : layers) {
    outputs.push_back(l.pattern_out);
    inputs.push_back(l.cfg.guide_path);
    for (const auto& s : l.cfg.shapes)
      if (s.rfind("builtin:", 0) != 0) inputs.push_back(s);
  }
  refuse_outputs_over_inputs(outputs, inputs);

  int width = scene.width, height = scene.height;
  if (width == 0) {
    const ImageSize native = probe_image_size(scene.guide_path, scene.guide.max_side, scene.guide.max_bytes);
    default_render_size(native.width, native.height, 512, width, height);
  }
  check_render_memory(width, height, kRenderBytesPerPixel, args.has("size") ? "--size" : scene.source + ": /size");
  for (Layer& l : layers) {
    l.guide = load_guide(l.cfg.guide_path, width, height, l.cfg.guide);
    l.shapes = load_shapes_of(l.cfg.shapes, l.cfg.source);
    l.objective = make_objective(l.cfg.objective, l.guide, l.shapes);
    check_objective(*l.strategy, *l.objective, l.cfg.source);
  }

  const int threads = scene.threads > 0 ? scene.threads : tbb::info::default_concurrency();
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));

  RunMetadata scene_meta;
  scene_meta.run_id = make_run_id();
  scene_meta.config_json = doc.dump();
  scene_meta.host = host_name();
  scene_meta.start_time = utc_now_iso8601();
  scene_meta.seed = scene.seed;
  scene_meta.threads = threads;
  scene_meta.width = width;
  scene_meta.height = height;
  scene_meta.objective = layers.front().objective->name();
  scene_meta.z_lower_bound = 0.0;
  for (const Layer& l : layers) scene_meta.z_lower_bound += l.objective->lower_bound() / static_cast<double>(layers.size());

  if (force) {
    std::error_code ec;
    fs::remove(out, ec);
  }
  install_stop_signals();
  const Activity optimizing("optimizing into " + out.string());
  if (layered) {
    std::vector<std::string> names;
    for (const Layer& l : layers) names.push_back(l.name);
    create_layered_run(out, scene_meta, names);
  }
  const bool terminal = ::isatty(STDERR_FILENO) == 1;
  std::vector<RunSummary> summaries;
  bool interrupted = false;
  try {
    for (std::size_t k = 0; k < layers.size() && !interrupted; ++k) {
      Layer& l = layers[k];
      if (layered && !args.flag_set("quiet"))
        std::fprintf(stderr, "layer %zu/%zu '%s': %s\n", k + 1, layers.size(), l.name.c_str(), l.cfg.guide_path.c_str());
      RunMetadata meta = scene_meta;
      meta.strategy = l.strategy->name();
      meta.config_json = l.cfg.document.dump();
      meta.guide_path = l.cfg.guide_path.string();
      meta.guide_sha1 = file_sha1(l.cfg.guide_path);
      meta.seed = l.cfg.seed;
      meta.candidates = l.strategy->candidates();
      meta.shapes = l.cfg.shapes;
      meta.layout = l.strategy->layout();
      meta.objective = l.objective->name();
      meta.z_lower_bound = l.objective->lower_bound();
      if (layered) meta.layer_name = l.name;
      l.pattern.width = width;
      l.pattern.height = height;
      l.pattern.shapes = l.cfg.shapes;
      summaries.push_back(optimize_layer(l, meta, out, layered ? "/layers/" + std::to_string(k) : "",
                                         args.flag_set("quiet"), terminal, preview_out));
      interrupted = !stop_reason_is_done(summaries.back().reason);
      std::printf("%s%s%s\n", layered ? ("layer " + l.name + ": ").c_str() : "", summaries.back().brief().c_str(),
                  interrupted && k + 1 < layers.size() ? " (later layers not run)" : "");
    }
    std::vector<const Pattern*> patterns;
    std::vector<const ShapeSet*> shape_sets;
    for (const Layer& l : layers) patterns.push_back(&l.pattern), shape_sets.push_back(&l.shapes);
    write_image(render_out, render_layers(patterns, shape_sets, width, height));
  } catch (const std::exception& e) {
    if (layered) finish_layered_run(out, "failed", e.what(), summaries);
    throw;
  }
  if (layered)
    finish_layered_run(out, interrupted ? "stopped" : "done",
                       interrupted ? stop_reason_name(summaries.back().reason) : "every layer finished", summaries);
  std::string written = out.string();
  for (const Layer& l : layers) written += ", " + l.pattern_out.string();
  std::printf("wrote %s, %s\n", written.c_str(), render_out.c_str());
  return 0;
}

}  // namespace lp::cli
