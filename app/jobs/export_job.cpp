// The body of `lightplan export`, moved here from app/cli/cmd_export.cpp so the studio runs the
// same code.
#include "app/jobs/export_job.h"

#include <algorithm>
#include <cstdio>
#include <memory>

#include "framework/animate/animation_options.h"
#include "framework/animate/motion.h"
#include "framework/core/config_sections.h"
#include "framework/core/error.h"
#include "framework/core/output_file.h"
#include "framework/core/scene_layers.h"
#include "framework/export/gltf_export.h"
#include "framework/export/point_cloud.h"
#include "framework/pattern/pattern_io.h"
#include "framework/track/run_pattern.h"

namespace lp::jobs {

namespace fs = std::filesystem;

namespace {

// Keys of glTF animation data above this make files most tools choke on (and GLB's 32-bit
// lengths end at 4 GiB).
constexpr std::size_t kMaxKeyBytes = std::size_t{2} << 30;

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
  const long long seed = lr.integer("seed", 1);
  if (seed < 0) lr.fail("seed", "must be >= 0");
  animation = parse_animation_options(lr.find("animation"), chosen->source, static_cast<std::uint64_t>(seed));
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

ExportResult run_export(const ExportRequest& r) {
  const bool force = r.force;
  ExportOptions o;
  AnimationOptions animation;
  if (r.config) o = read_export_config(*r.config, r.layer, animation);
  if (r.metres_per_pixel) o.metres_per_pixel = *r.metres_per_pixel;
  if (r.fps) {
    o.fps = *r.fps;
    o.fps_given = true;
  }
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

  const Pattern pattern = load_input(r.input, r.layer);
  const ShapeSet shapes = load_shapes(pattern.shapes);
  for (const auto& s : shapes)
    for (const auto& w : s->warnings) std::fprintf(stderr, "lightplan: warning: %s\n", w.c_str());
  std::unique_ptr<PoseSequence> poses;
  if (frames > 0) poses = make_poses(pattern, o, animation, frames);

  const SceneFrame frame{pattern.width, pattern.height, o.metres_per_pixel};
  const PoseTrack track = sample_poses(pattern, poses.get(), frame, kMaxKeyBytes);
  GltfSceneInfo info;
  tinygltf::Model model = build_gltf_scene(pattern, shapes, track, frame, &info);
  ExportResult result;
  result.bytes = write_gltf_scene(model, out, container);
  result.instances = pattern.instances.size();
  result.meshes = info.meshes;
  result.materials = info.materials;
  result.frames = track.frames;
  result.fps = track.fps;
  result.animated = poses != nullptr;
  if (want_points) {
    result.point_bytes = write_point_clouds(pattern, track, points);
    result.first_points = point_cloud_path(points, 0);
    result.last_points = point_cloud_path(points, track.frames - 1);
  }
  return result;
}

}  // namespace lp::jobs
