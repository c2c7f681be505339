#pragma once
// What `lightplan export` does after reading its flags, shared with the studio: the pattern, or
// every layer of a layered run (and their motion), as a glTF scene, optionally with a point-cloud
// sequence. Every input and output
// path is checked before anything is written.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>

#include "app/jobs/job_warnings.h"
#include "framework/export/export_options.h"

namespace lp::jobs {

struct ExportRequest {
  std::filesystem::path input;                  // RUN.h5 or PATTERN.json
  std::optional<std::filesystem::path> config;  // with an "export" block (and "animation")
  std::string layer;                            // only this layer of a layered run: its name or index
  std::filesystem::path out;                    // SCENE.glb or SCENE.gltf
  long long frames = 0;                         // 0: a still scene
  std::optional<double> fps, metres_per_pixel;  // the flags, already checked
  std::optional<std::filesystem::path> points;  // PREFIX of the point clouds
  bool force = false;
  WarnFn warn;  // what a front end does with a warning (a shape's, say); required
};

struct ExportResult {
  std::size_t instances = 0, layers = 1, meshes = 0, materials = 0;
  long long frames = 0;
  double fps = 0.0;
  bool animated = false;
  std::uintmax_t bytes = 0, point_bytes = 0;
  std::filesystem::path first_points, last_points;
};

ExportResult run_export(const ExportRequest& request);

}  // namespace lp::jobs
