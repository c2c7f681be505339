// Speed of antialiased coloured frames (issue: animation): 1920x1080, 500 instances.
#include <benchmark/benchmark.h>

#include <tbb/global_control.h>

#include "benchmarks/workloads.h"
#include "framework/render/frame_renderer.h"

namespace lp {

static void BM_Frame1080p500(benchmark::State& state) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(state.range(0)));
  const auto w = bench::frames(1920, 1080, 500, 60.0);
  FrameRenderer renderer;
  FrameStyle style;
  Image out;
  for (auto _ : state) {
    renderer.render(w.pattern, w.shapes, style, out);
    benchmark::DoNotOptimize(out.data.data());
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_Frame1080p500)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace lp
