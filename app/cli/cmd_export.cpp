// lightplan export: a pattern (optionally animated) as a glTF 2.0 scene for DCC tools, and as a
// point-cloud sequence for Houdini and particle tools (docs/export-format.md). Every input and
// output path is checked before anything is written.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>

#include "framework/animate/animation_options.h"
#include "framework/animate/motion.h"
#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "app/cli/common_options.h"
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

// Frames of keys sampled at once before they go to the key file: about 64 MiB of them.
constexpr std::size_t kChunkKeyBytes = std::size_t{64} << 20;

// `layer` (a name or index, for a layered scene) picks whose "animation" block moves the export.
ExportOptions read_export_config(const fs::path& path, const std::string& layer, AnimationOptions& animation) {
  const Json doc = parse_json_file(path);
  const std::string source = path.string();
  if (!doc.is_object()) fail_input(source, "must hold one JSON object");
  ObjectReader root(doc, source, "");
  ExportOptions o = parse_export_options(root.find("export"), source);
  root.allow(kConfigSections);  // the other commands' sections pass; a key in none is an error
  root.finish();
  const std::vector<LayerConfig> layers = expand_layers(doc, source);
  if (has_layers(doc) && layer.empty())
    fail_input(source, "/layers: a layered scene is exported one layer at a time: give --layer NAME");
  if (!has_layers(doc) && !layer.empty()) fail_input("--layer", layer + ": " + source + " has no \"layers\"");
  const LayerConfig* chosen = &layers.front();
  if (!layer.empty()) {
    const auto it = std::find_if(layers.begin(), layers.end(),
                                 [&](const LayerConfig& l) { return l.name == layer || std::to_string(l.index) == layer; });
    if (it == layers.end()) fail_input("--layer", layer + ": " + source + " has no such layer");
    chosen = &*it;
  }
  ObjectReader lr(chosen->doc, chosen->source, "");
  animation = parse_animation_options(lr.find("animation"), chosen->source, lr.unsigned_integer("seed", 1));
  return o;
}

// The same motion `lightplan animate` renders, frame by frame.
class MotionPoses final : public PoseSequence {
 public:
  MotionPoses(const Pattern& base, const AnimationOptions& o, long long frames) : motion_(base, o), frames_(frames), fps_(o.fps) {}
  long long frames() const override { return frames_; }
  double fps() const override { return fps_; }
  void pose(long long, Pattern& out) override { motion_.next(out); }

 private:
  Motion motion_;
  long long frames_;
  double fps_;
};

Pattern load_input(const fs::path& input, const std::string& layer) {
  if (input.extension() == ".h5" || input.extension() == ".hdf5") return load_run_layer(input, layer).pattern;
  if (!layer.empty()) fail_input("--layer", layer + ": " + input.string() + " is a pattern file, not a layered run");
  return load_pattern(input);
}

double read_positive(const Args& args, const std::string& flag, std::string (*problem)(double)) {
  const double v = args.get_double(flag, 0.0);
  if (const std::string p = problem(v); !p.empty()) fail_input("--" + flag, quote_number(v) + ": " + p);
  return v;
}

std::unique_ptr<PoseSequence> make_poses(const Pattern& pattern, const ExportOptions& o, const AnimationOptions& animation,
                                         long long frames) {
  if (o.motion == ExportMotion::TestSine) return std::make_unique<SineMotion>(pattern, frames, o.fps);
  // The keys follow the animation's own clock: its oscillators are defined per frame at its fps.
  if (o.fps_given && o.fps != animation.fps)
    fail_input("--fps", quote_number(o.fps) + ": the \"animation\" motion runs at its own fps (/animation/fps = " +
                            quote_number(animation.fps) + "); set that instead");
  return std::make_unique<MotionPoses>(pattern, animation, frames);
}

}  // namespace

int cmd_export(int argc, char** argv, int first) {
  Args args("export", "lightplan export (RUN.h5 | PATTERN.json) [CONFIG.json] [--frames N] -o SCENE.glb|SCENE.gltf",
            "Writes the pattern as a glTF 2.0 scene: one mesh per elemental shape, one node per instance (translation,\n"
            "rotation, scale; its colour as a material) and the orthographic camera that reproduces the render. With\n"
            "--frames N, one animation with a key per frame for every instance. With --points PREFIX, also\n"
            "PREFIX.%04d.csv per frame with Houdini's attribute names (P, orient, pscale, Cd). The 3D frame and the\n"
            "files are described in docs/export-format.md.");
  args.positional("INPUT", "the pattern file (PATTERN.json) or the optimizer's run file (RUN.h5)");
  args.positional("CONFIG.json", "a config with an \"export\" block (and \"animation\" for --frames)", false);
  args.option("output", "SCENE", "the scene to write: .glb, or .gltf (buffer embedded, or external: see the config)");
  args.option("frames", "N", "export an animation of N frames");
  args.option("fps", "F", "frames per second of the animation's keys (test_sine motion)", "30");
  args.option("metres-per-pixel", "M", "size of one pixel in the scene, metres", "0.01");
  args.option("points", "PREFIX", "also write the point-cloud sequence PREFIX.%04d.csv (PREFIX = DIR/name)");
  args.option("layer", "NAME", "the layer of a layered run to export (its name or index)");
  args.flag("force", "overwrite existing outputs");
  if (!args.parse(argc, argv, first)) return 0;
  const auto t0 = std::chrono::steady_clock::now();

  if (!args.has("output")) fail_input("export", "missing -o SCENE.glb (see 'lightplan export --help')");
  const bool force = args.flag_set("force");
  ExportOptions o;
  AnimationOptions animation;
  if (!args.pos("CONFIG.json").empty()) o = read_export_config(args.pos("CONFIG.json"), args.get("layer", ""), animation);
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

  const Pattern pattern = load_input(args.pos("INPUT"), args.get("layer", ""));
  std::vector<fs::path> outputs = {out}, inputs = pattern_inputs(args.pos("INPUT"), pattern);
  if (container == GltfContainer::GltfExternal) outputs.push_back(external_bin_path(out));
  for (long long k = 0; want_points && k < std::max(frames, 1LL); ++k) outputs.push_back(point_cloud_path(points, k));
  if (!args.pos("CONFIG.json").empty()) inputs.push_back(args.pos("CONFIG.json"));
  refuse_outputs_over_inputs(outputs, inputs);
  const ShapeSet shapes = load_shapes_of(pattern.shapes, args.pos("INPUT"));
  std::unique_ptr<PoseSequence> poses;
  if (frames > 0) poses = make_poses(pattern, o, animation, frames);

  const Activity exporting("exporting " + out.string());
  const SceneFrame frame{pattern.width, pattern.height, o.metres_per_pixel};
  // The keys go to a file beside the output a chunk of frames at a time, and from there into the
  // scene as it is written, so memory never holds them all (20,000 instances x 1,000 frames took
  // 2.7 GB when the track, the glTF buffer and tinygltf's GLB copy each held them).
  const long long chunk_frames = static_cast<long long>(
      std::max<std::size_t>(1, kChunkKeyBytes / std::max<std::size_t>(1, pattern.instances.size() * kKeyBytes)));
  std::unique_ptr<KeyFile> keys;
  if (poses && !pattern.instances.empty()) keys = std::make_unique<KeyFile>(out, pattern.instances.size(), poses->frames());
  std::uintmax_t point_bytes = 0;
  const PoseTrack track = sample_poses_in_chunks(pattern, poses.get(), frame, kMaxKeyBytes, chunk_frames,
                                                 [&](long long first, PoseTrack& chunk) {
                                                   if (keys) keys->write(first, chunk);
                                                   if (want_points) point_bytes += write_point_clouds(pattern, chunk, points, first);
                                                 });
  GltfSceneInfo info;
  tinygltf::Model model = build_gltf_scene(pattern, shapes, track, frame, &info);
  const std::uintmax_t bytes = write_gltf_scene_streamed(model, out, container, info, keys.get());
  std::printf("wrote %s (%zu instances, %zu meshes, %zu materials, %lld frame%s%s, %.1f MB)\n", out.c_str(),
              pattern.instances.size(), info.meshes, info.materials, track.frames, track.frames == 1 ? "" : "s",
              poses ? (" at " + quote_number(track.fps) + " fps").c_str() : "", static_cast<double>(bytes) / 1e6);
  if (want_points) {
    const std::uintmax_t pb = point_bytes;
    std::printf("wrote %s .. %s (%lld files, %.1f MB)\n", point_cloud_path(points, 0).c_str(),
                point_cloud_path(points, track.frames - 1).c_str(), track.frames, static_cast<double>(pb) / 1e6);
  }
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("export took %.2f s\n", s);
  return 0;
}

}  // namespace lp::cli
