// Scale (issue #18): a pattern of 100,000 instances at 1920x1080 (each about 8 pixels across)
// animated from nothing to its first frame on 2 threads, the way `lightplan animate` does it:
// the motion set-up (fuzzy C-means into sqrt(N/4) = 158 groups, the excitations) and the first
// pose and coloured render. Target: under 10 s on 2 cores. It took over 60 s in fuzzy C-means
// before the centres were fitted on a sample of the instances.
//   BM_AnimateFirstFrame/N/T   N instances, T threads
#include <benchmark/benchmark.h>

#include <tbb/global_control.h>

#include "benchmarks/workloads.h"
#include "framework/animate/fuzzy_cmeans.h"
#include "framework/animate/motion.h"
#include "framework/render/frame_renderer.h"

namespace lp {

static void BM_AnimateFirstFrame(benchmark::State& state) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(state.range(1)));
  const bench::Workload w = bench::frames(1920, 1080, static_cast<int>(state.range(0)), 8.0);
  FrameRenderer renderer;
  FrameStyle style;
  Pattern pose;
  Image out;
  for (auto _ : state) {
    Motion motion(w.pattern, AnimationOptions{});
    motion.next(pose);
    renderer.render(pose, w.shapes, style, out);
    benchmark::DoNotOptimize(out.data.data());
  }
  state.counters["groups"] = AnimationOptions{}.group_count(w.pattern.instances.size());
}
BENCHMARK(BM_AnimateFirstFrame)
    ->Args({100000, 2})
    ->Args({100000, 1})
    ->Args({10000, 2})
    ->Unit(benchmark::kSecond)
    ->UseRealTime()
    ->Iterations(1);

// The grouping alone, on every instance centre.
static void BM_FuzzyCMeans(benchmark::State& state) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(state.range(1)));
  const bench::Workload w = bench::frames(1920, 1080, static_cast<int>(state.range(0)), 8.0);
  std::vector<std::array<double, 2>> centres;
  for (const auto& in : w.pattern.instances) centres.push_back({in.x, in.y});
  FuzzyCMeansOptions o;
  o.clusters = AnimationOptions{}.group_count(centres.size());
  o.tolerance = 1e-5;
  o.max_iterations = 200;
  int iterations = 0;
  for (auto _ : state) {
    const FuzzyCMeansResult r = fuzzy_cmeans(centres, o);
    iterations = r.iterations;
    benchmark::DoNotOptimize(r.membership.data());
  }
  state.counters["iterations"] = iterations;
}
BENCHMARK(BM_FuzzyCMeans)->Args({100000, 2})->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1);

}  // namespace lp
