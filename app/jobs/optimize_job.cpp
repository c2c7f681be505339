// The body of `lightplan optimize`, moved here from app/cli/cmd_optimize.cpp so the studio runs
// the same code. run.h5 is written in place rather than under a temporary name: a reader can
// follow it live (SWMR) at the name it was given, and a killed run leaves a readable file where
// the user looks for it (its status stays "running"). So it is never overwritten without force,
// and every input is checked before it is created. The JSON and PNG outputs are atomic as usual.
#include "app/jobs/optimize_job.h"

#include <algorithm>
#include <chrono>
#include <optional>

#include <tbb/info.h>

#include "app/jobs/shapes_of.h"
#include "framework/animate/guide_groups.h"
#include "framework/core/error.h"
#include "framework/core/memory_budget.h"
#include "framework/core/output_file.h"
#include "framework/core/scene_layers.h"
#include "framework/image/guide.h"
#include "framework/image/image_io.h"
#include "framework/objective/objective_registry.h"
#include "framework/pattern/pattern_io.h"
#include "framework/render/frame_renderer.h"
#include "framework/render/shape_loader.h"
#include "framework/track/layered_run.h"
#include "framework/track/preview_observer.h"
#include "framework/track/progress_observer.h"
#include "framework/track/run_metadata.h"
#include "strategies/registry.h"

namespace lp::jobs {

namespace fs = std::filesystem;

namespace {

// Optimizes one layer (the whole run, for a config without layers) into `group` of the run file
// and writes its pattern file; an exception marks the layer's record failed and passes on.
RunSummary optimize_layer(OptimizeLayer& l, std::size_t k, const RunMetadata& meta, const fs::path& out,
                          const std::string& group, const OptimizeHooks& hooks, const fs::path& preview_out) {
  Budget budget = l.cfg.stop;
  budget.interrupt = hooks.interrupt;
  budget.clock = hooks.clock;
  const Objective& objective = *l.objective;
  const bool recording = !out.empty();
  std::optional<Hdf5Recorder> recorder;
  if (recording) recorder.emplace(out, meta, l.cfg.track, &l.shapes, group);
  ProgressObserver progress(hooks.progress, hooks.terminal, budget);
  progress.set_reference_seconds(meta.reference_seconds);
  std::optional<PreviewObserver> preview;
  Observers observers;
  if (recorder) observers.push_back(&*recorder);
  if (!hooks.quiet && hooks.progress) observers.push_back(&progress);
  if (recording && l.cfg.track.preview) {
    preview.emplace(preview_out, l.shapes, l.cfg.track.preview_every_s);
    observers.push_back(&*preview);
  }
  if (hooks.add_observers) hooks.add_observers(k, observers);
  try {
    RunSummary summary =
        l.strategy->run(Problem{objective, l.guide, l.shapes, l.cfg.seed}, l.pattern, budget, observers);
    if (recording) save_pattern(l.pattern_out, l.pattern);
    return summary;
  } catch (const std::exception& e) {
    if (recorder) recorder->fail(e.what());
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

// The objective's quality reference and the seconds computing it took (`seconds`, added to):
// density's z_ht is searched at its first call, before the run clock starts.
QualityReference timed_reference(const Objective& objective, double& seconds) {
  const auto t0 = std::chrono::steady_clock::now();
  QualityReference r = objective.quality_reference();
  seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

// A layered root's reference: the mean of its layers' values, with their label when they agree
// ("z_ref" when they do not), proven only if every layer's is.
QualityReference mean_reference(const std::vector<OptimizeLayer>& layers, double& seconds) {
  QualityReference mean = timed_reference(*layers.front().objective, seconds);
  mean.value = 0.0;
  mean.proven = true;
  for (const OptimizeLayer& l : layers) {
    const QualityReference r = timed_reference(*l.objective, seconds);
    mean.value += r.value / static_cast<double>(layers.size());
    if (r.label != mean.label) mean = {mean.value, "z_ref", mean.proven, "a mean of the layers' references"};
    mean.proven = mean.proven && r.proven;
  }
  return mean;
}

fs::path sibling(const fs::path& out, const std::string& suffix) {
  fs::path p = out;
  p.replace_extension();
  p += suffix;
  return p;
}

}  // namespace

std::string absolute_spec(const std::string& spec) {
  if (spec.rfind("builtin:", 0) == 0 || spec.empty()) return spec;
  return fs::absolute(spec).lexically_normal().string();
}

void set_config_guide(Json& doc, const std::string& path) {
  if (doc.contains("guide") && doc["guide"].is_object()) doc["guide"]["path"] = absolute_spec(path);
  else doc["guide"] = absolute_spec(path);
}

void set_config_shapes(Json& doc, const std::vector<std::string>& specs) {
  Json list = Json::array();
  for (const auto& s : specs) list.push_back(absolute_spec(s));
  doc["shapes"] = list;
}

std::string config_source(const fs::path& config) { return config.empty() ? "optimize" : config.string(); }

namespace {

// The run file and what is written beside it: each refused where it exists (unless forced) or
// would overwrite an input (the config, a guide, a shape).
void check_optimize_outputs(PreparedOptimize& job, const fs::path& config) {
  const bool force = job.force;
  const fs::path& out = job.out;
  std::vector<OptimizeLayer>& layers = job.layers;
  job.render_out = sibling(out, ".png");
  job.preview_out = sibling(out, ".preview.png");
  check_output_path(out, force);
  check_output_path(job.render_out, force);
  for (OptimizeLayer& l : layers) {
    l.pattern_out = sibling(out, job.layered ? "." + l.name + ".pattern.json" : ".pattern.json");
    check_output_path(l.pattern_out, force);
  }
  if (std::any_of(layers.begin(), layers.end(), [](const OptimizeLayer& l) { return l.cfg.track.preview; }))
    check_output_path(job.preview_out, true);
  std::vector<fs::path> outputs = {out, job.render_out, job.preview_out}, inputs;
  if (!config.empty()) inputs.push_back(config);
  for (const OptimizeLayer& l : layers) {
    outputs.push_back(l.pattern_out);
    inputs.push_back(l.cfg.guide_path);
    for (const auto& s : l.cfg.shapes)
      if (s.rfind("builtin:", 0) != 0) inputs.push_back(s);
  }
  refuse_outputs_over_inputs(outputs, inputs);
}

// The scene's attributes in the run file: its id, config, host, seed, size and reference.
RunMetadata optimize_scene_metadata(const PreparedOptimize& job, const RunConfig& scene) {
  RunMetadata scene_meta;
  scene_meta.run_id = make_run_id();
  scene_meta.config_json = job.doc.dump();
  scene_meta.host = host_name();
  scene_meta.start_time = utc_now_iso8601();
  scene_meta.seed = scene.seed;
  scene_meta.threads = job.threads;
  scene_meta.width = job.width;
  scene_meta.height = job.height;
  scene_meta.objective = job.layers.front().objective->name();
  scene_meta.z_lower_bound = 0.0;
  for (const OptimizeLayer& l : job.layers)
    scene_meta.z_lower_bound += l.objective->lower_bound() / static_cast<double>(job.layers.size());
  scene_meta.reference_seconds = 0.0;
  scene_meta.reference = mean_reference(job.layers, scene_meta.reference_seconds);
  return scene_meta;
}

}  // namespace

PreparedOptimize prepare_optimize(OptimizeRequest request) {
  require_warn_sink(request.warn, "OptimizeRequest");
  PreparedOptimize job;
  job.doc = std::move(request.doc);
  const Json& doc = job.doc;
  const fs::path& config_path = request.config;
  job.layered = has_layers(doc);
  const std::string source = request.source.empty() ? config_source(config_path) : request.source;
  const std::vector<LayerConfig> layer_configs = expand_layers(doc, source);
  const fs::path base_dir = !request.base_dir.empty() ? request.base_dir
                            : config_path.empty()     ? fs::current_path()
                                                      : fs::absolute(config_path).parent_path();
  const Image* guide_image = job.guide_image = request.guide_image;

  // Every layer's config, strategy, guide and shapes are read and checked before anything is written.
  std::vector<OptimizeLayer>& layers = job.layers;
  for (const LayerConfig& lc : layer_configs) {
    OptimizeLayer l;
    l.name = lc.name;
    l.cfg = read_run_config(lc.doc, lc.source, base_dir);
    if (l.cfg.guide_path.empty() && !guide_image)
      fail_input(l.cfg.source, "/guide: no guide image (give --guide G or \"guide\": \"plan.png\" in the config)");
    l.strategy = request.strategy ? request.strategy(l.cfg) : make_pipeline(l.cfg.strategy, l.cfg.source, "/strategy");
    layers.push_back(std::move(l));
  }
  const RunConfig& scene = layers.front().cfg;  // size and threads are scene-wide
  if (guide_image && job.layered)
    fail_input(source, "/layers: a guide given as an array is for a config without layers");

  job.force = request.force;
  job.out = request.out;
  if (!job.out.empty())
    check_optimize_outputs(job, request.config);  // without a run file (Python's run_file=None) nothing is written

  int width = scene.width, height = scene.height;
  if (width == 0) {
    const ImageSize native = guide_image
                                 ? ImageSize{guide_image->width, guide_image->height}
                                 : probe_image_size(scene.guide_path, scene.guide.max_side, scene.guide.max_bytes);
    default_render_size(native.width, native.height, 512, width, height);
  }
  check_render_memory(width, height, kOptimizeBytesPerPixel,
                      request.size_flag.empty() ? scene.source + ": /size" : request.size_flag);
  job.width = width;
  job.height = height;
  for (OptimizeLayer& l : layers) {
    const Image* g = guide_image;
    l.guide =
        g ? guide_from_pixels(g->data.data(), g->width, g->height, 1, -1, width, height, l.cfg.guide, "guide array")
          : load_guide(l.cfg.guide_path, width, height, l.cfg.guide);
    l.shapes = load_shapes_of(l.cfg.shapes, l.cfg.source, request.warn);
    // The motion's groups come from the guide's light before any instance exists, with the
    // config's animation block (groups, fuzzifier, seed), so the pattern moves by identity
    // (docs/animation.md, "Which motion a file gets"); a bad block fails here, before any output.
    // The objective of the moving pattern (in_motion) reads the same block.
    const Json& d = l.cfg.document;
    const AnimationOptions motion =
        parse_animation_options(d.contains("animation") ? &d["animation"] : nullptr, l.cfg.source, l.cfg.seed);
    l.cfg.objective.animation = d.contains("animation") ? d["animation"] : Json();
    l.cfg.objective.seed = l.cfg.seed;
    l.objective = make_objective(l.cfg.objective, l.guide, l.shapes);
    check_objective(*l.strategy, *l.objective, l.cfg.source);
    l.pattern.has_ids = true;
    l.pattern.groups = guide_groups(l.guide, motion);
  }

  job.threads = scene.threads > 0 ? scene.threads : tbb::info::default_concurrency();

  job.scene_meta = optimize_scene_metadata(job, scene);
  return job;
}

OptimizeResult run_optimize(PreparedOptimize& job, const OptimizeHooks& hooks) {
  const fs::path& out = job.out;
  const bool layered = job.layered;
  std::vector<OptimizeLayer>& layers = job.layers;
  const bool recording = !out.empty();
  if (recording) make_output_folders({out});  // the pattern, render and preview go beside it
  if (recording && job.force) {
    std::error_code ec;
    fs::remove(out, ec);
  }
  if (recording && layered) {
    std::vector<std::string> names;
    for (const OptimizeLayer& l : layers) names.push_back(l.name);
    create_layered_run(out, job.scene_meta, names);
  }
  OptimizeResult result;
  std::vector<RunSummary>& summaries = result.summaries;
  bool& interrupted = result.interrupted;
  try {
    for (std::size_t k = 0; k < layers.size() && !interrupted; ++k) {
      OptimizeLayer& l = layers[k];
      if (hooks.on_layer_begin) hooks.on_layer_begin(k, l);
      RunMetadata meta = job.scene_meta;
      meta.strategy = l.strategy->name();
      meta.config_json = l.cfg.document.dump();
      meta.guide_path = job.guide_image ? "(array)" : l.cfg.guide_path.string();
      meta.guide_sha1 = job.guide_image ? "" : file_sha1(l.cfg.guide_path);
      meta.seed = l.cfg.seed;
      meta.candidates = l.strategy->candidates();
      meta.shapes = l.cfg.shapes;
      meta.layout = l.strategy->layout();
      meta.objective = l.objective->name();
      meta.z_lower_bound = l.objective->lower_bound();
      double seconds = 0.0;  // the reference was found when the job was prepared (the scene's)
      meta.reference = timed_reference(*l.objective, seconds);
      if (layered) meta.reference_seconds = seconds;  // its root holds the time for every layer
      meta.z_divisor = l.objective->z_divisor();
      meta.has_ids = l.pattern.has_ids;
      meta.groups = l.pattern.groups;
      if (layered) meta.layer_name = l.name;
      l.pattern.width = job.width;
      l.pattern.height = job.height;
      l.pattern.shapes = l.cfg.shapes;
      summaries.push_back(
          optimize_layer(l, k, meta, out, layered ? "/layers/" + std::to_string(k) : "", hooks, job.preview_out));
      interrupted = !stop_reason_is_done(summaries.back().reason);
      if (hooks.on_layer_end) hooks.on_layer_end(k, l, summaries.back(), interrupted && k + 1 < layers.size());
    }
    std::vector<const Pattern*> patterns;
    std::vector<const ShapeSet*> shape_sets;
    for (const OptimizeLayer& l : layers) patterns.push_back(&l.pattern), shape_sets.push_back(&l.shapes);
    if (recording) write_image(job.render_out, render_layers(patterns, shape_sets, job.width, job.height));
  } catch (const std::exception& e) {
    if (recording && layered) finish_layered_run(out, "failed", e.what(), summaries);
    throw;
  }
  if (recording && layered)
    finish_layered_run(out, interrupted ? "stopped" : "done",
                       interrupted ? stop_reason_name(summaries.back().reason) : "every layer finished", summaries);
  return result;
}

}  // namespace lp::jobs
