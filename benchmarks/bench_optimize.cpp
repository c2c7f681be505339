// Speed of the cell-heuristic loop (issue #3): on W1 with K = 12 and 2 threads, candidate
// evaluations per second (target >= 5,000) and iterations per second (target >= 400). Each
// benchmark iteration is one optimizer iteration: propose and evaluate 12 candidates in parallel,
// pick, and recompute the heuristics when one is accepted.
#include <benchmark/benchmark.h>

#include <time.h>

#include <tbb/global_control.h>

#include "benchmarks/workloads.h"
#include "framework/objective/mean_abs_difference.h"
#include "strategies/cell_heuristic/cell_heuristic.h"

namespace lp {

static void BM_W1_CellHeuristicLoop(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  const auto w = bench::w1();
  MeanAbsDifference objective(w.guide, w.shapes);
  CellHeuristic::Options o;  // K = 12
  o.scale_min = 24;
  o.scale_max = 40;  // W1's instances are ~32 px
  CellHeuristic strategy(o);
  Pattern pattern = w.pattern;
  std::int64_t iterations = 0, accepted = 0;
  double z = 0;
  timespec cpu0{}, cpu1{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &cpu0);
  // Runs the real loop in chunks of 50 iterations so Google Benchmark's timer sees each chunk.
  for (auto _ : state) {
    Budget b;
    b.max_iterations = 50;
    const RunSummary s =
        strategy.run(Problem{objective, w.guide, w.shapes, static_cast<std::uint64_t>(iterations + 1)}, pattern, b, {});
    iterations += s.iterations;
    accepted += s.accepted;
    z = s.z_final;
  }
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &cpu1);
  const double cpu_s = (cpu1.tv_sec - cpu0.tv_sec) + 1e-9 * (cpu1.tv_nsec - cpu0.tv_nsec);
  // On a machine shared with other jobs, wall-clock rates understate what 2 idle cores give;
  // evaluations per CPU-second of this process, times the threads, bounds that from above.
  state.counters["evaluations_per_cpu_s"] = static_cast<double>(iterations) * o.candidates / cpu_s;
  state.counters["evaluations_per_s"] =
      benchmark::Counter(static_cast<double>(iterations) * o.candidates, benchmark::Counter::kIsRate);
  state.counters["iterations_per_s"] = benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kIsRate);
  state.counters["accept_rate"] = static_cast<double>(accepted) / std::max<std::int64_t>(1, iterations);
  state.counters["instances"] = static_cast<double>(pattern.instances.size());
  state.counters["z"] = z;
}
BENCHMARK(BM_W1_CellHeuristicLoop)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);

}  // namespace lp
