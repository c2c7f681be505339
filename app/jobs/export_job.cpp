// The body of `lightplan export`, moved here from app/cli/cmd_export.cpp so the studio runs the
// same code: a pattern, or every layer of a layered run (optionally animated). The run file is
// only read.
#include "app/jobs/export_job.h"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <optional>

#include "app/jobs/shapes_of.h"
#include "app/jobs/layer_names.h"
#include "framework/animate/animation_options.h"
#include "framework/animate/motion.h"
#include "framework/core/config_sections.h"
#include "framework/core/error.h"
#include "framework/core/memory_budget.h"
#include "framework/core/output_file.h"
#include "framework/core/scene_layers.h"
#include "framework/export/gltf_export.h"
#include "framework/export/point_cloud.h"
#include "framework/pattern/pattern_io.h"
#include "framework/render/shape_loader.h"
#include "framework/track/run_pattern.h"

namespace lp::jobs {

namespace fs = std::filesystem;

namespace {

// Keys of glTF animation data above this make files most tools choke on (and GLB's 32-bit
// lengths end at 4 GiB).
constexpr std::size_t kMaxKeyBytes = std::size_t{2} << 30;

struct LayerMotion {
  std::string name;  // "" for a plain config
  AnimationOptions animation;
};

struct ExportConfig {
  ExportOptions options;
  bool layered = false;
  std::vector<LayerMotion> layers;  // every layer's "animation" block (one for a plain config)
};

ExportConfig read_export_config(const fs::path& path) {
  const Json doc = parse_json_file(path);
  const std::string source = path.string();
  if (!doc.is_object()) fail_input(source, "must hold one JSON object");
  ObjectReader root(doc, source, "");
  ExportConfig c;
  c.options = parse_export_options(root.find("export"), source);
  root.allow(kConfigSections);  // the other commands' sections pass; a key in none is an error
  root.finish();
  c.layered = has_layers(doc);
  for (const LayerConfig& l : expand_layers(doc, source)) {
    ObjectReader lr(l.doc, l.source, "");
    c.layers.push_back(
        {l.name, parse_animation_options(lr.find("animation"), l.source, lr.unsigned_integer("seed", 1))});
  }
  return c;
}

// The same motion `lightplan animate` renders, frame by frame.
class MotionPoses final : public PoseSequence {
 public:
  MotionPoses(const Pattern& base, const AnimationOptions& o, long long frames)
      : motion_(base, o, frames), frames_(frames), fps_(o.fps) {}
  long long frames() const override { return frames_; }
  double fps() const override { return fps_; }
  void pose(long long, Pattern& out) override { motion_.next(out); }

 private:
  Motion motion_;
  long long frames_;
  double fps_;
};

// Every layer of a layered run (or the one `--layer` names), the run's finished layers when it
// stopped early; a pattern file or flat run is one layer without a name.
std::vector<RunLayer> load_input(const fs::path& input, const std::string& layer,
                                 std::vector<std::string>& unfinished) {
  if (input.extension() != ".h5" && input.extension() != ".hdf5") {
    if (!layer.empty()) fail_input("--layer", layer + ": " + input.string() + " is a pattern file, not a layered run");
    return {RunLayer{.pattern = load_pattern(input)}};
  }
  if (!layer.empty()) {
    RunLayer one = load_run_layer(input, layer);
    if (one.name.empty()) fail_input("--layer", layer + ": " + input.string() + " has no layers");
    return {std::move(one)};
  }
  return load_run_layers(input, {}, &unfinished);
}

// A layered run goes with the layered config it was optimized from, a flat input with a plain one.
void match_config(const std::vector<RunLayer>& layers, const ExportConfig& config, const fs::path& config_path,
                  const fs::path& input, const std::string& layer_flag) {
  const bool layered = !layers.front().name.empty();
  if (layered && !config.layered) {
    if (!layer_flag.empty()) fail_input("--layer", layer_flag + ": " + config_path.string() + " has no \"layers\"");
    fail_input(config_path.string(), "has no \"layers\", but " + input.string() +
                                         " is a layered run: export it with the layered config it was optimized from");
  }
  if (!layered && config.layered)
    fail_input(config_path.string(), "/layers: the config is layered, but " + input.string() + " holds one pattern");
}

// The config's "animation" block of each input layer: a layered run's from its layered config
// (matched by name), a flat one's from a plain config (defaults without one).
std::vector<AnimationOptions> motions_for(const std::vector<RunLayer>& layers, const ExportConfig* config,
                                          const fs::path& config_path, const fs::path& input) {
  std::vector<AnimationOptions> out;
  if (!config) {
    if (!layers.front().name.empty())
      fail_input(input.string(),
                 "is a layered run: its motion comes from the layered config it was optimized from "
                 "(give CONFIG.json)");
    return {AnimationOptions{}};
  }
  for (const RunLayer& l : layers) {
    const auto it = std::find_if(config->layers.begin(), config->layers.end(),
                                 [&](const LayerMotion& m) { return m.name == l.name; });
    if (it == config->layers.end())
      fail_input(config_path.string(), "/layers: no layer '" + l.name + "' (the run's layers are its layers)");
    out.push_back(it->animation);
  }
  return out;
}

}  // namespace

// Each layer's keys over `frames` (none for a still scene): the test sine, or the animation's
// own motion at its own fps (a --fps other than that is refused).
std::vector<std::unique_ptr<PoseSequence>> export_poses(const std::vector<RunLayer>& inputs, const ExportOptions& o,
                                                        const std::optional<ExportConfig>& config,
                                                        const fs::path& config_path, const fs::path& input,
                                                        long long frames) {
  std::vector<std::unique_ptr<PoseSequence>> poses;
  if (frames > 0) {
    if (o.motion == ExportMotion::TestSine) {
      for (const RunLayer& l : inputs) poses.push_back(std::make_unique<SineMotion>(l.pattern, frames, o.fps));
    } else {
      const std::vector<AnimationOptions> motions =
          motions_for(inputs, config ? &*config : nullptr, config_path, input);
      for (std::size_t k = 0; k < inputs.size(); ++k) {
        // The keys follow the animation's own clock: its oscillators are defined per frame at its fps.
        if (o.fps_given && o.fps != motions[k].fps)
          fail_input("--fps", quote_number(o.fps) +
                                  ": the \"animation\" motion runs at its own fps (/animation/fps = " +
                                  quote_number(motions[k].fps) + "); set that instead");
        if (motions[k].fps != motions.front().fps)
          fail_input(config_path.string(), "/animation/fps: every layer must run at the first's " +
                                               quote_number(motions.front().fps) + " fps");
        poses.push_back(std::make_unique<MotionPoses>(inputs[k].pattern, motions[k], frames));
      }
    }
  }
  return poses;
}

namespace {
// The config's export options with the request's flags over them.
ExportOptions export_options(const ExportRequest& r, const std::optional<ExportConfig>& config) {
  ExportOptions o = config ? config->options : ExportOptions{};
  if (r.metres_per_pixel) o.metres_per_pixel = *r.metres_per_pixel;
  if (r.fps) {
    o.fps = *r.fps;
    o.fps_given = true;
  }
  return o;
}
}  // namespace

ExportResult run_export(const ExportRequest& r) {
  require_warn_sink(r.warn, "ExportRequest");
  const bool force = r.force;
  const fs::path config_path = r.config.value_or(fs::path());
  std::optional<ExportConfig> config;
  if (r.config) config = read_export_config(*r.config);
  const ExportOptions o = export_options(r, config);
  const long long frames = r.frames;

  const fs::path& out = r.out;
  const GltfContainer container = container_for(out, o.external_bin);
  check_output_path(out, force);
  if (container == GltfContainer::GltfExternal) check_output_path(external_bin_path(out), force);
  PointCloudOptions points;
  const bool want_points = r.points.has_value();
  if (want_points) {
    points.prefix = *r.points;
    points.start_number = o.points_start_number;
    if (points.prefix.filename().empty()) fail_input("--points", "'" + points.prefix.string() + "': expected DIR/name");
    for (long long k = 0; k < std::max(frames, 1LL); ++k) check_output_path(point_cloud_path(points, k), force);
  }

  const fs::path& input = r.input;
  std::vector<std::string> unfinished;
  std::vector<RunLayer> inputs = load_input(input, r.layer, unfinished);
  if (config) match_config(inputs, *config, config_path, input, r.layer);
  std::vector<ShapeSet> shapes;
  std::vector<fs::path> outputs = {out}, input_files = {input};
  if (container == GltfContainer::GltfExternal) outputs.push_back(external_bin_path(out));
  for (long long k = 0; want_points && k < std::max(frames, 1LL); ++k) outputs.push_back(point_cloud_path(points, k));
  if (!config_path.empty()) input_files.push_back(config_path);
  for (const RunLayer& l : inputs) {
    const auto files = pattern_inputs(input, l.pattern);
    input_files.insert(input_files.end(), files.begin() + 1, files.end());
  }
  refuse_outputs_over_inputs(outputs, input_files);
  for (const RunLayer& l : inputs) {
    shapes.push_back(load_shapes_of(
        l.pattern.shapes, l.name.empty() ? input.string() : input.string() + " layer '" + l.name + "'", r.warn));
    if (l.pattern.width != inputs.front().pattern.width || l.pattern.height != inputs.front().pattern.height)
      fail_input(input.string(), "layer '" + l.name + "' is not the size of the first layer");
  }
  const std::vector<std::unique_ptr<PoseSequence>> poses = export_poses(inputs, o, config, config_path, input, frames);
  warn_unfinished(input, inputs, unfinished, "exporting", r.warn);  // only once nothing more can fail
  std::vector<ExportLayer> layers;
  for (std::size_t k = 0; k < inputs.size(); ++k)
    layers.push_back({inputs[k].name, &inputs[k].pattern, &shapes[k], poses.empty() ? nullptr : poses[k].get()});

  const Pattern& first_pattern = inputs.front().pattern;
  const SceneFrame frame{first_pattern.width, first_pattern.height, o.metres_per_pixel};
  std::optional<PointCloudWriter> cloud;
  if (want_points) cloud.emplace(layers, points);
  make_output_folders(outputs);
  const Activity exporting("exporting " + out.string());
  GltfSceneInfo info;
  const std::uintmax_t bytes = export_gltf_scene(
      layers, frame, out, container,
      [&](const FrameKeys& keys) {
        if (cloud) cloud->write(keys);
      },
      kMaxKeyBytes, &info);
  ExportResult result;
  result.bytes = bytes;
  result.instances = scene_instances(layers);
  result.layers = layers.size();
  result.meshes = info.meshes;
  result.materials = info.materials;
  result.frames = info.frames;
  result.fps = info.fps;
  result.animated = frames > 0;
  if (cloud) {
    result.point_bytes = cloud->bytes();
    result.first_points = point_cloud_path(points, 0);
    result.last_points = point_cloud_path(points, info.frames - 1);
  }
  return result;
}

}  // namespace lp::jobs
