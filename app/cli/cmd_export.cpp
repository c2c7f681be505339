// lightplan export: a pattern, or every layer of a layered run (optionally animated), as a glTF
// 2.0 scene for DCC tools, and as a point-cloud sequence for Houdini, Blender's Geometry Nodes
// and particle tools (docs/export-format.md). Every input and output path is checked before
// anything is written; the run file is only read.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>

#include "framework/animate/animation_options.h"
#include "framework/animate/motion.h"
#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "app/cli/common_options.h"
#include "app/cli/layer_names.h"
#include "framework/core/config_sections.h"
#include "framework/core/error.h"
#include "framework/core/memory_budget.h"
#include "framework/core/output_file.h"
#include "framework/core/scene_layers.h"
#include "framework/export/export_options.h"
#include "framework/export/gltf_export.h"
#include "framework/export/point_cloud.h"
#include "framework/pattern/pattern_io.h"
#include "framework/render/shape_loader.h"
#include "framework/track/run_pattern.h"

namespace lp::cli {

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
    c.layers.push_back({l.name, parse_animation_options(lr.find("animation"), l.source, lr.unsigned_integer("seed", 1))});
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
std::vector<RunLayer> load_input(const fs::path& input, const std::string& layer, std::vector<std::string>& unfinished) {
  if (input.extension() != ".h5" && input.extension() != ".hdf5") {
    if (!layer.empty()) fail_input("--layer", layer + ": " + input.string() + " is a pattern file, not a layered run");
    return {RunLayer{"", load_pattern(input), ""}};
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
      fail_input(input.string(), "is a layered run: its motion comes from the layered config it was optimized from "
                                 "(give CONFIG.json)");
    return {AnimationOptions{}};
  }
  for (const RunLayer& l : layers) {
    const auto it = std::find_if(config->layers.begin(), config->layers.end(), [&](const LayerMotion& m) { return m.name == l.name; });
    if (it == config->layers.end())
      fail_input(config_path.string(), "/layers: no layer '" + l.name + "' (the run's layers are its layers)");
    out.push_back(it->animation);
  }
  return out;
}

double read_positive(const Args& args, const std::string& flag, std::string (*problem)(double)) {
  const double v = args.get_double(flag, 0.0);
  if (const std::string p = problem(v); !p.empty()) fail_input("--" + flag, quote_number(v) + ": " + p);
  return v;
}

}  // namespace

int cmd_export(int argc, char** argv, int first) {
  Args args("export", "lightplan export (RUN.h5 | PATTERN.json) [CONFIG.json] [--frames N] -o SCENE.glb|SCENE.gltf",
            "Writes the pattern as a glTF 2.0 scene: one mesh per elemental shape, one node per instance (translation,\n"
            "rotation, scale; its colour as a material) and the orthographic camera that reproduces the render; a\n"
            "layered run gives every layer, each a node named after it over its instances (--layer picks one). With\n"
            "--frames N, one animation with a key per frame for every instance. With --points PREFIX, also\n"
            "PREFIX.%04d.csv per frame with Houdini's attribute names (P, orient, pscale, Cd), which\n"
            "scripts/blender_points.py instances in Blender. The 3D frame and the files are described in\n"
            "docs/export-format.md; 'lightplan options export' lists the config's keys.");
  args.positional("INPUT", "the pattern file (PATTERN.json) or the optimizer's run file (RUN.h5)");
  args.positional("CONFIG.json", "a config with an \"export\" block (and \"animation\" for --frames)", false);
  args.option("output", "SCENE", "the scene to write: .glb, or .gltf (buffer embedded, or external: see the config)");
  args.option("frames", "N", "export an animation of N frames");
  args.option("fps", "F", "frames per second of the animation's keys (test_sine motion)", "30");
  args.option("metres-per-pixel", "M", "size of one pixel in the scene, metres", "0.01");
  args.option("points", "PREFIX", "also write the point-cloud sequence PREFIX.%04d.csv (PREFIX = DIR/name)");
  args.option("layer", "NAME", "export only this layer of a layered run (its name or index)");
  args.flag("force", "overwrite existing outputs");
  if (!args.parse(argc, argv, first)) return 0;
  const auto t0 = std::chrono::steady_clock::now();

  if (!args.has("output")) fail_input("export", "missing -o SCENE.glb (see 'lightplan export --help')");
  const bool force = args.flag_set("force");
  const fs::path config_path = args.pos("CONFIG.json");
  std::optional<ExportConfig> config;
  if (!config_path.empty()) config = read_export_config(config_path);
  ExportOptions o = config ? config->options : ExportOptions{};
  if (args.has("metres-per-pixel")) o.metres_per_pixel = read_positive(args, "metres-per-pixel", metres_per_pixel_problem);
  if (args.has("fps")) {
    o.fps = read_positive(args, "fps", fps_problem);
    o.fps_given = true;
  }
  long long frames = 0;
  if (args.has("frames")) {
    frames = args.get_int("frames", 0);
    if (frames < 1 || frames > 1'000'000) fail_input("--frames", std::to_string(frames) + ": must be a frame count in [1, 1000000]");
  }

  const fs::path out = args.get("output");
  const GltfContainer container = container_for(out, o.external_bin);
  check_output_path(out, force);
  if (container == GltfContainer::GltfExternal) check_output_path(external_bin_path(out), force);
  PointCloudOptions points;
  const bool want_points = args.has("points");
  if (want_points) {
    points.prefix = args.get("points");
    points.start_number = o.points_start_number;
    if (points.prefix.filename().empty()) fail_input("--points", "'" + points.prefix.string() + "': expected DIR/name");
    for (long long k = 0; k < std::max(frames, 1LL); ++k) check_output_path(point_cloud_path(points, k), force);
  }

  const fs::path input = args.pos("INPUT");
  std::vector<std::string> unfinished;
  std::vector<RunLayer> inputs = load_input(input, args.get("layer", ""), unfinished);
  if (config) match_config(inputs, *config, config_path, input, args.get("layer", ""));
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
    shapes.push_back(load_shapes_of(l.pattern.shapes, l.name.empty() ? input.string() : input.string() + " layer '" + l.name + "'"));
    if (l.pattern.width != inputs.front().pattern.width || l.pattern.height != inputs.front().pattern.height)
      fail_input(input.string(), "layer '" + l.name + "' is not the size of the first layer");
  }
  std::vector<std::unique_ptr<PoseSequence>> poses;
  if (frames > 0) {
    if (o.motion == ExportMotion::TestSine) {
      for (const RunLayer& l : inputs) poses.push_back(std::make_unique<SineMotion>(l.pattern, frames, o.fps));
    } else {
      const std::vector<AnimationOptions> motions = motions_for(inputs, config ? &*config : nullptr, config_path, input);
      for (std::size_t k = 0; k < inputs.size(); ++k) {
        // The keys follow the animation's own clock: its oscillators are defined per frame at its fps.
        if (o.fps_given && o.fps != motions[k].fps)
          fail_input("--fps", quote_number(o.fps) + ": the \"animation\" motion runs at its own fps (/animation/fps = " +
                                  quote_number(motions[k].fps) + "); set that instead");
        if (motions[k].fps != motions.front().fps)
          fail_input(config_path.string(), "/animation/fps: every layer must run at the first's " + quote_number(motions.front().fps) + " fps");
        poses.push_back(std::make_unique<MotionPoses>(inputs[k].pattern, motions[k], frames));
      }
    }
  }
  warn_unfinished(input, inputs, unfinished, "exporting");  // only once nothing more can fail
  std::vector<ExportLayer> layers;
  for (std::size_t k = 0; k < inputs.size(); ++k)
    layers.push_back({inputs[k].name, &inputs[k].pattern, &shapes[k], poses.empty() ? nullptr : poses[k].get()});

  const Pattern& first_pattern = inputs.front().pattern;
  const SceneFrame frame{first_pattern.width, first_pattern.height, o.metres_per_pixel};
  std::optional<PointCloudWriter> cloud;
  if (want_points) cloud.emplace(layers, points);
  const Activity exporting("exporting " + out.string());
  GltfSceneInfo info;
  const std::uintmax_t bytes = export_gltf_scene(
      layers, frame, out, container, [&](const FrameKeys& keys) { if (cloud) cloud->write(keys); }, kMaxKeyBytes, &info);
  const std::size_t instances = scene_instances(layers);
  std::printf("wrote %s (%zu instances%s, %zu meshes, %zu materials, %lld frame%s%s, %.1f MB)\n", out.c_str(), instances,
              layers.size() > 1 ? (" in " + std::to_string(layers.size()) + " layers").c_str() : "", info.meshes,
              info.materials, info.frames, info.frames == 1 ? "" : "s",
              frames > 0 ? (" at " + quote_number(info.fps) + " fps").c_str() : "", static_cast<double>(bytes) / 1e6);
  if (cloud)
    std::printf("wrote %s .. %s (%lld files, %.1f MB)\n", point_cloud_path(points, 0).c_str(),
                point_cloud_path(points, info.frames - 1).c_str(), info.frames, static_cast<double>(cloud->bytes()) / 1e6);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("export took %.2f s\n", s);
  return 0;
}

}  // namespace lp::cli
