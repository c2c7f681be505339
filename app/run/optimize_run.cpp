#include "app/run/optimize_run.h"

#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <optional>

#include <tbb/global_control.h>
#include <tbb/info.h>

#include "framework/core/error.h"
#include "framework/core/output_file.h"
#include "framework/core/scene_layers.h"
#include "framework/image/guide.h"
#include "framework/image/image_io.h"
#include "framework/objective/objective_registry.h"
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

namespace lp {

namespace fs = std::filesystem;

namespace {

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
RunSummary optimize_layer(Layer& l, const RunMetadata& meta, const OptimizeRequest& rq, const std::string& group,
                          bool terminal, const fs::path& preview_out) {
  Budget budget = l.cfg.stop;
  budget.interrupt = rq.interrupt ? rq.interrupt : &stop_flag();
  const Objective& objective = *l.objective;
  const bool recording = !rq.out.empty();
  std::optional<Hdf5Recorder> recorder;
  if (recording) recorder.emplace(rq.out, meta, l.cfg.track, &l.shapes, group);
  ProgressObserver progress(stderr, terminal, budget);
  std::optional<PreviewObserver> preview;
  Observers observers;
  if (recorder) observers.push_back(&*recorder);
  if (!rq.quiet) observers.push_back(&progress);
  if (recording && l.cfg.track.preview) {
    preview.emplace(preview_out, l.shapes, l.cfg.track.preview_every_s);
    observers.push_back(&*preview);
  }
  observers.insert(observers.end(), rq.observers.begin(), rq.observers.end());
  try {
    RunSummary summary = l.strategy->run(Problem{objective, l.guide, l.shapes, l.cfg.seed}, l.pattern, budget, observers);
    if (recording) save_pattern(l.pattern_out, l.pattern);
    return summary;
  } catch (const std::exception& e) {
    if (recorder) recorder->fail(e.what());
    throw;
  }
}

// The layers white on black, each over the ones before it: what the run found, at a glance.
Image render_layers(const std::vector<Layer>& layers, int width, int height) {
  FrameRenderer renderer;
  Image image(width, height, 3), layer;
  for (const Layer& l : layers) {
    renderer.coverage(l.pattern, l.shapes, FrameStyle{}.subsamples, layer);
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

std::string absolute_spec(const std::string& spec) {
  if (spec.rfind("builtin:", 0) == 0 || spec.empty()) return spec;
  return fs::absolute(spec).lexically_normal().string();
}

}  // namespace

void set_config_guide(Json& doc, const std::string& path) {
  if (doc.contains("guide") && doc["guide"].is_object()) doc["guide"]["path"] = absolute_spec(path);
  else doc["guide"] = absolute_spec(path);
}

void set_config_shapes(Json& doc, const std::vector<std::string>& specs) {
  Json list = Json::array();
  for (const auto& s : specs) list.push_back(absolute_spec(s));
  doc["shapes"] = list;
}

OptimizeResult run_optimize(const OptimizeRequest& rq) {
  const Json& doc = rq.doc;
  const bool layered = has_layers(doc);
  const std::vector<LayerConfig> layer_configs = expand_layers(doc, rq.source);
  const bool recording = !rq.out.empty();

  // Every layer's config, strategy, guide and shapes are read and checked before anything is written.
  std::vector<Layer> layers;
  for (const LayerConfig& lc : layer_configs) {
    Layer l;
    l.name = lc.name;
    l.cfg = read_run_config(lc.doc, lc.source, rq.base_dir);
    if (l.cfg.guide_path.empty() && !rq.guide_image)
      fail_input(l.cfg.source, "/guide: no guide image (give --guide G or \"guide\": \"plan.png\" in the config)");
    l.strategy = rq.strategy ? rq.strategy(l.cfg) : make_pipeline(l.cfg.strategy, l.cfg.source, "/strategy");
    layers.push_back(std::move(l));
  }
  const RunConfig& scene = layers.front().cfg;  // size and threads are scene-wide
  if (rq.guide_image && layered) fail_input(rq.source, "/layers: a guide given as an array is for a config without layers");

  const fs::path& out = rq.out;
  const fs::path render_out = sibling(out, ".png"), preview_out = sibling(out, ".preview.png");
  if (recording) {
    check_output_path(out, rq.force);
    check_output_path(render_out, rq.force);
    for (Layer& l : layers) {
      l.pattern_out = sibling(out, layered ? "." + l.name + ".pattern.json" : ".pattern.json");
      check_output_path(l.pattern_out, rq.force);
    }
    if (std::any_of(layers.begin(), layers.end(), [](const Layer& l) { return l.cfg.track.preview; }))
      check_output_path(preview_out, true);
  }

  int width = scene.width, height = scene.height;
  if (width == 0) {
    const ImageSize native = rq.guide_image ? ImageSize{rq.guide_image->width, rq.guide_image->height}
                                            : probe_image_size(scene.guide_path, scene.guide.max_side);
    default_render_size(native.width, native.height, 512, width, height);
  }
  for (Layer& l : layers) {
    const Image* g = rq.guide_image;
    l.guide = g ? guide_from_pixels(g->data.data(), g->width, g->height, 1, -1, width, height, l.cfg.guide, "guide array")
                : load_guide(l.cfg.guide_path, width, height, l.cfg.guide);
    l.shapes = load_shapes(l.cfg.shapes);
    for (const auto& s : l.shapes)
      for (const auto& w : s->warnings) std::fprintf(stderr, "lightplan: warning: %s\n", w.c_str());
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

  if (recording && rq.force) {
    std::error_code ec;
    fs::remove(out, ec);
  }
  if (rq.signals) install_stop_signals();
  if (recording && layered) {
    std::vector<std::string> names;
    for (const Layer& l : layers) names.push_back(l.name);
    create_layered_run(out, scene_meta, names);
  }
  const bool terminal = ::isatty(STDERR_FILENO) == 1;
  OptimizeResult result;
  std::vector<RunSummary>& summaries = result.summaries;
  bool& interrupted = result.interrupted;
  try {
    for (std::size_t k = 0; k < layers.size() && !interrupted; ++k) {
      Layer& l = layers[k];
      if (layered && !rq.quiet)
        std::fprintf(stderr, "layer %zu/%zu '%s': %s\n", k + 1, layers.size(), l.name.c_str(), l.cfg.guide_path.c_str());
      RunMetadata meta = scene_meta;
      meta.strategy = l.strategy->name();
      meta.config_json = l.cfg.document.dump();
      meta.guide_path = rq.guide_image ? "(array)" : l.cfg.guide_path.string();
      meta.guide_sha1 = rq.guide_image ? "" : file_sha1(l.cfg.guide_path);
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
      summaries.push_back(optimize_layer(l, meta, rq, layered ? "/layers/" + std::to_string(k) : "", terminal, preview_out));
      interrupted = !stop_reason_is_done(summaries.back().reason);
      result.layers.push_back(l.name);
      result.patterns.push_back(l.pattern);
      if (rq.report)
        std::printf("%s%s%s\n", layered ? ("layer " + l.name + ": ").c_str() : "", summaries.back().brief().c_str(),
                    interrupted && k + 1 < layers.size() ? " (later layers not run)" : "");
    }
    if (recording) write_image(render_out, render_layers(layers, width, height));
  } catch (const std::exception& e) {
    if (recording && layered) finish_layered_run(out, "failed", e.what(), summaries);
    throw;
  }
  if (recording && layered)
    finish_layered_run(out, interrupted ? "stopped" : "done",
                       interrupted ? stop_reason_name(summaries.back().reason) : "every layer finished", summaries);
  if (recording) {
    result.written.push_back(out);
    for (const Layer& l : layers) result.written.push_back(l.pattern_out);
    result.written.push_back(render_out);
  }
  return result;
}

}  // namespace lp
