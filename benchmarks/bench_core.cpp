// Speed of the core (issue #2): render + score one candidate of W1, and the cell heuristics
// (binary mask, R, its summed-area table and every g_i) of W1. Reports ns per covered pixel.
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
  const auto scratch = objective.make_scratch();
  double z = 0;
  for (auto _ : state) {
    z = objective.evaluate(w.pattern, *scratch);
    benchmark::DoNotOptimize(z);
  }
  const double px = covered_pixels(w);
  state.counters["covered_px"] = px;
  state.counters["ns_per_covered_px"] =
      benchmark::Counter(px * state.iterations() * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["z"] = z;
}
BENCHMARK(BM_W1_RenderAndScore)->Unit(benchmark::kMicrosecond);

// What the cell heuristic runs once per reference: the fused path (binary mask into the scratch,
// R and its summed-area table swept four rows at a time, every lattice and instance g_i).
static void BM_W1_CellIndices(benchmark::State& state) {
  const auto w = bench::w1();
  CellScratch scratch;
  CellIndices cells;
  for (auto _ : state) {
    compute_cell_indices(w.guide, w.pattern, w.shapes, 32, 1.0, scratch, cells);
    benchmark::DoNotOptimize(cells.lattice.data());
  }
}
BENCHMARK(BM_W1_CellIndices)->Unit(benchmark::kMicrosecond);

// The same indices the old way (and the way `lightplan score` still goes): render_mask, the
// full DifferenceMap table with z, then compute_cell_indices from the table.
static void BM_W1_CellIndicesViaTable(benchmark::State& state) {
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
BENCHMARK(BM_W1_CellIndicesViaTable)->Unit(benchmark::kMicrosecond);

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

namespace lp {
// The rasterizer alone: every instance's spans of W1, consumed by a counter.
static void BM_W1_RasterOnly(benchmark::State& state) {
  const auto w = bench::w1();
  RasterScratch rs;
  for (auto _ : state) {
    long n = 0;
    for (const auto& inst : w.pattern.instances)
      rasterize_instance(*w.shapes[inst.shape], inst, w.pattern.width, w.pattern.height, rs,
                         [&](int, int x0, int x1) { n += x1 - x0; });
    benchmark::DoNotOptimize(n);
  }
}
BENCHMARK(BM_W1_RasterOnly)->Unit(benchmark::kMicrosecond);
}  // namespace lp
