// Loading a shape of about 100,000 triangles as GLB (tinygltf), FBX and OBJ (assimp), issue 28:
// the assimp formats should load within 2x of the GLB. The files are made by
// benchmarks/bench_shapes.sh (Blender: one UV sphere, 250 segments x 201 rings = 100,000
// triangles, exported three ways) into LIGHTPLAN_BENCH_SHAPES; run one format per process
// (--benchmark_filter=.../glb) so "peak_MiB", the process's peak resident memory, is that
// format's. load_shape is the whole path a command takes: read, parse, flatten, unit-size, outline.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "framework/render/shape_loader.h"

namespace lp {

namespace {

std::string shape_file(const char* ext) {
  const char* dir = std::getenv("LIGHTPLAN_BENCH_SHAPES");
  return std::string(dir ? dir : "out/bench-shapes") + "/sphere100k." + ext;
}

void load(benchmark::State& state, const char* ext) {
  const std::string file = shape_file(ext);
  if (!std::filesystem::exists(file)) {
    state.SkipWithError((file + " missing: run benchmarks/bench_shapes.sh").c_str());
    return;
  }
  std::size_t triangles = 0;
  rusage before{}, self_before{};
  ::getrusage(RUSAGE_CHILDREN, &before);
  ::getrusage(RUSAGE_SELF, &self_before);
  for (auto _ : state) {
    const ShapePtr s = load_shape(file);
    triangles = s->mesh.triangles.size();
    benchmark::DoNotOptimize(s);
  }
  // The assimp formats import in a child process (lightplan-import, assimp_helper.h): its CPU
  // and its peak memory are counted too ("child_ms" per load; "peak_MiB" the larger peak), and
  // both processes' page faults per load ("faults", "child_faults"): on a virtual machine each
  // costs microseconds, and a fresh process faults in every page it touches.
  rusage self{}, children{};
  ::getrusage(RUSAGE_SELF, &self);
  ::getrusage(RUSAGE_CHILDREN, &children);
  auto ms = [](const timeval& t) { return t.tv_sec * 1e3 + t.tv_usec / 1e3; };
  const double child_ms = ms(children.ru_utime) + ms(children.ru_stime) - ms(before.ru_utime) - ms(before.ru_stime);
  const auto n = static_cast<double>(state.iterations());
  state.counters["triangles"] = static_cast<double>(triangles);
  state.counters["child_ms"] = child_ms / n;
  state.counters["faults"] = static_cast<double>(self.ru_minflt - self_before.ru_minflt) / n;
  state.counters["child_faults"] = static_cast<double>(children.ru_minflt - before.ru_minflt) / n;
  state.counters["peak_MiB"] = std::max(self.ru_maxrss, children.ru_maxrss) / 1024.0;
  state.counters["MB"] = static_cast<double>(std::filesystem::file_size(file)) / 1e6;
}

}  // namespace

static void BM_LoadShape_glb(benchmark::State& s) { load(s, "glb"); }
static void BM_LoadShape_fbx(benchmark::State& s) { load(s, "fbx"); }
static void BM_LoadShape_obj(benchmark::State& s) { load(s, "obj"); }
BENCHMARK(BM_LoadShape_glb)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_LoadShape_fbx)->Unit(benchmark::kMillisecond)->MinTime(2.0);
BENCHMARK(BM_LoadShape_obj)->Unit(benchmark::kMillisecond)->MinTime(2.0);

}  // namespace lp
