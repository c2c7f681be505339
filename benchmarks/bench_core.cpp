// Speed of the core (issue: foundation): render + score one candidate of W1, and the cell
// heuristics (difference table and every g_i) of W1. Reports ns per covered pixel.
#include <benchmark/benchmark.h>

#include "benchmarks/workloads.h"
#include "framework/objective/difference_map.h"
#include "framework/objective/mean_abs_difference.h"

namespace lp {

static double covered_pixels(const bench::Workload& w) {
  // Sum of every instance's own covered pixels (overlaps counted per instance: that is the work).
  RasterScratch s;
  double n = 0;
  for (const auto& inst : w.pattern.instances)
    rasterize_instance(*w.shapes[inst.shape], inst, w.pattern.width, w.pattern.height, s,
                       [&](int, int x0, int x1) { n += x1 - x0; });
  return n;
}

static void BM_W1_RenderAndScore(benchmark::State& state) {
  const auto w = bench::w1();
  MeanAbsDifference objective(w.guide, w.shapes);
  Scratch scratch;
  double z = 0;
  for (auto _ : state) {
    z = objective.evaluate(w.pattern, scratch);
    benchmark::DoNotOptimize(z);
  }
  const double px = covered_pixels(w);
  state.counters["covered_px"] = px;
  state.counters["ns_per_covered_px"] =
      benchmark::Counter(px * state.iterations() * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["z"] = z;
}
BENCHMARK(BM_W1_RenderAndScore)->Unit(benchmark::kMicrosecond);

static void BM_W1_CellIndices(benchmark::State& state) {
  const auto w = bench::w1();
  RasterScratch rs;
  DifferenceMap map;
  for (auto _ : state) {
    const auto mask = render_mask(w.pattern, w.shapes, rs);
    map.compute(w.guide, mask);
    auto cells = compute_cell_indices(map, w.pattern, 32);
    benchmark::DoNotOptimize(cells.lattice.data());
  }
}
BENCHMARK(BM_W1_CellIndices)->Unit(benchmark::kMicrosecond);

static void BM_W1_CellIndicesTableOnly(benchmark::State& state) {
  const auto w = bench::w1();
  RasterScratch rs;
  const auto mask = render_mask(w.pattern, w.shapes, rs);
  DifferenceMap map;
  for (auto _ : state) {
    map.compute(w.guide, mask);
    auto cells = compute_cell_indices(map, w.pattern, 32);
    benchmark::DoNotOptimize(cells.lattice.data());
  }
}
BENCHMARK(BM_W1_CellIndicesTableOnly)->Unit(benchmark::kMicrosecond);

}  // namespace lp
