// Speed of `lightplan export` (issue #8: 5,000 instances x 300 frames in under 10 s): sampling
// the poses and streaming their keys into the .glb, and writing the CSV point sequence.
#include <benchmark/benchmark.h>

#include <filesystem>

#include <unistd.h>

#include "benchmarks/workloads.h"
#include "framework/export/gltf_export.h"
#include "framework/export/point_cloud.h"

namespace lp {

namespace {

namespace fs = std::filesystem;

fs::path scratch_dir() {
  const fs::path d = fs::temp_directory_path() / ("lightplan-bench-export-" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

}  // namespace

// The whole .glb export; the counter "MB" is the file size.
static void BM_ExportGlb(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0)), frames = static_cast<int>(state.range(1));
  const auto w = bench::frames(1920, 1080, n, 24.0);
  const SceneFrame frame{w.pattern.width, w.pattern.height, 0.01};
  const fs::path dir = scratch_dir();
  std::uintmax_t bytes = 0;
  for (auto _ : state) {
    SineMotion motion(w.pattern, frames, 30.0);
    const std::vector<ExportLayer> layers = {{"", &w.pattern, &w.shapes, frames > 1 ? &motion : nullptr}};
    bytes = export_gltf_scene(layers, frame, dir / "scene.glb", GltfContainer::Glb, {}, std::size_t{2} << 30);
  }
  state.counters["MB"] = static_cast<double>(bytes) / 1e6;
  fs::remove_all(dir);
}
BENCHMARK(BM_ExportGlb)
    ->Args({5000, 1})
    ->Args({5000, 300})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(3);

// The CSV point sequence of the same poses (one file per frame), sampled without a scene.
static void BM_ExportPoints(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0)), frames = static_cast<int>(state.range(1));
  const auto w = bench::frames(1920, 1080, n, 24.0);
  const SceneFrame frame{w.pattern.width, w.pattern.height, 0.01};
  const fs::path dir = scratch_dir();
  std::uintmax_t bytes = 0;
  for (auto _ : state) {
    SineMotion motion(w.pattern, frames, 30.0);
    const std::vector<ExportLayer> layers = {{"", &w.pattern, &w.shapes, &motion}};
    TrackSummary track = plan_track(layers, std::size_t{2} << 30);
    PointCloudWriter writer(layers, {dir / "pts", 1});
    sample_poses(layers, frame, track, [&](const FrameKeys& k) { writer.write(k); });
    bytes = writer.bytes();
  }
  state.counters["MB"] = static_cast<double>(bytes) / 1e6;
  fs::remove_all(dir);
}
BENCHMARK(BM_ExportPoints)->Args({5000, 300})->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

}  // namespace lp
