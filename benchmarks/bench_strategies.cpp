// Speed of the issue #4 strategies on W1 (2 threads unless noted): candidate evaluations per
// second of random_search and simulated_annealing against the cell heuristic (target: within
// 10%), and the time ceres_refine takes on a W1-like pattern (target: <= 2 s on 2 cores).
// On a shared machine wall-clock rates are noisy: each benchmark also reports evaluations per
// CPU-second of this process.
#include <benchmark/benchmark.h>

#include <time.h>

#include <tbb/global_control.h>

#include "benchmarks/workloads.h"
#include "framework/objective/mean_abs_difference.h"
#include "strategies/registry.h"

namespace lp {

namespace {

double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

// W1's instances are ~32 px: every strategy gets the same scale range and K = 12.
const char* block_for(int which) {
  switch (which) {
    case 0:
      return R"({"type": "cell_heuristic", "scale_min": 24, "scale_max": 40})";
    case 1:
      return R"({"type": "random_search", "scale_min": 24, "scale_max": 40})";
    case 2:
      return R"({"type": "simulated_annealing", "scale_min": 24, "scale_max": 40})";
    default:
      return R"({"type": "simulated_annealing", "moves": "cell_heuristic", "scale_min": 24, "scale_max": 40})";
  }
}

}  // namespace

static void BM_W1_Loop(benchmark::State& state) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
  const auto w = bench::w1();
  MeanAbsDifference objective(w.guide, w.shapes);
  auto strategy = make_strategy(Json::parse(block_for(static_cast<int>(state.range(0)))), "bench", "/strategy");
  state.SetLabel(strategy->name() + (state.range(0) == 3 ? " (cell moves)" : "") +
                 (state.range(1) ? ", from W1 each chunk" : ", running on"));
  // Range 1 = 1: every chunk restarts from W1's 300 instances, so the strategies are timed on the
  // same instance count (left to run on, random moves thin the pattern and evaluate faster).
  const bool restart = state.range(1) == 1;
  Pattern pattern = w.pattern;
  std::int64_t evaluations = 0, iterations = 0, accepted = 0;
  const double cpu0 = cpu_seconds();
  for (auto _ : state) {
    if (restart) pattern = w.pattern;
    Budget b;
    b.max_iterations = restart ? 20 : 50;
    // A fresh seed per chunk, as bench_optimize does.
    const RunSummary s = strategy->run(
        Problem{objective, w.guide, w.shapes, static_cast<std::uint64_t>(iterations + 1)}, pattern, b, {});
    evaluations += s.evaluations;
    iterations += s.iterations;
    accepted += s.accepted;
  }
  const double cpu = cpu_seconds() - cpu0;
  state.counters["evaluations_per_s"] =
      benchmark::Counter(static_cast<double>(evaluations), benchmark::Counter::kIsRate);
  state.counters["evaluations_per_cpu_s"] = evaluations / cpu;
  state.counters["accept_rate"] = static_cast<double>(accepted) / std::max<std::int64_t>(1, iterations);
  state.counters["instances"] = static_cast<double>(pattern.instances.size());
}
BENCHMARK(BM_W1_Loop)->ArgsProduct({{0, 1, 2, 3}, {0, 1}})->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);

// W1's pattern after 300 cell-heuristic iterations stands in for "the final pattern of W1".
static void BM_W1_CeresRefine(benchmark::State& state) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, 2);
  const auto w = bench::w1();
  MeanAbsDifference objective(w.guide, w.shapes);
  Pattern start = w.pattern;
  {
    auto cells = make_strategy(Json::parse(block_for(0)), "bench", "/strategy");
    Budget b;
    b.max_iterations = 300;
    cells->run(Problem{objective, w.guide, w.shapes, 1}, start, b, {});
  }
  const std::string block =
      state.range(0) ? R"({"type": "ceres_refine", "refine_offsets": true})" : R"({"type": "ceres_refine"})";
  auto refine = make_strategy(Json::parse(block), "bench", "/strategy");
  state.SetLabel(state.range(0) ? "scales+offsets" : "scales");
  double z_in = 0, z_out = 0;
  const double cpu0 = cpu_seconds();
  for (auto _ : state) {
    Pattern p = start;
    const RunSummary s = refine->run(Problem{objective, w.guide, w.shapes, 1}, p, Budget{}, {});
    z_in = s.z_initial;
    z_out = s.z_final;
  }
  state.counters["cpu_s_per_run"] = (cpu_seconds() - cpu0) / static_cast<double>(state.iterations());
  state.counters["z_in"] = z_in;
  state.counters["z_out"] = z_out;
  state.counters["instances"] = static_cast<double>(start.instances.size());
}
BENCHMARK(BM_W1_CeresRefine)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(3);

}  // namespace lp
