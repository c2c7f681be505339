// Speed of `lightplan export` (issue #8: 5,000 instances x 300 frames in under 10 s): sampling
// the poses, building the glTF scene, writing the .glb, and writing the CSV point sequence.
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
    const PoseTrack track = sample_poses(w.pattern, frames > 1 ? &motion : nullptr, frame, std::size_t{4} << 30);
    tinygltf::Model m = build_gltf_scene(w.pattern, w.shapes, track, frame);
    bytes = write_gltf_scene(m, dir / "scene.glb", GltfContainer::Glb);
  }
  state.counters["MB"] = static_cast<double>(bytes) / 1e6;
  fs::remove_all(dir);
}
BENCHMARK(BM_ExportGlb)->Args({5000, 1})->Args({5000, 300})->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

// The CSV point sequence of the same track (one file per frame).
static void BM_ExportPoints(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0)), frames = static_cast<int>(state.range(1));
  const auto w = bench::frames(1920, 1080, n, 24.0);
  const SceneFrame frame{w.pattern.width, w.pattern.height, 0.01};
  SineMotion motion(w.pattern, frames, 30.0);
  const PoseTrack track = sample_poses(w.pattern, &motion, frame, std::size_t{4} << 30);
  const fs::path dir = scratch_dir();
  std::uintmax_t bytes = 0;
  for (auto _ : state) bytes = write_point_clouds(w.pattern, track, {dir / "pts", 1});
  state.counters["MB"] = static_cast<double>(bytes) / 1e6;
  fs::remove_all(dir);
}
BENCHMARK(BM_ExportPoints)->Args({5000, 300})->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(2);

}  // namespace lp
