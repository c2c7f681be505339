// Incremental evaluation and the local-move loop (issue 14): on W1 (512x512, 300 instances of
// about 32 px), the score of a one-instance move from its pixels alone (target: at most 2 us
// median on one core; a full evaluation, BM_W1_RenderAndScore, is ~244 us), with ns per touched
// pixel; and local_search's candidate evaluations per second on 2 threads (target >= 1,000,000).
// The same move under density (sigma 2) beside density's full evaluation, which it replaces.
// Under in_motion (issue 25), T = 8 frames of the default motion around mean_abs: a move at most
// 8 x the one-frame move's median, the loop at least 1/8 of the one-frame loop's evaluations/s.
#include <benchmark/benchmark.h>

#include <time.h>

#include <tbb/global_control.h>

#include "benchmarks/workloads.h"
#include "framework/animate/guide_groups.h"
#include "framework/animate/in_motion_objective.h"
#include "framework/core/rng.h"
#include "framework/objective/density.h"
#include "framework/objective/mean_abs_difference.h"
#include "framework/render/raster.h"
#include "strategies/local_search/local_search.h"

namespace lp {

namespace {

// 1024 one-instance moves of W1: an instance's centre moved by normal(0, 2) px and its rotation
// by normal(0, 10) degrees; and the pixels each touches (old and new placement).
std::vector<ChangeSet> w1_moves(const bench::Workload& w, double& touched_pixels) {
  std::vector<ChangeSet> moves(1024);
  Stream rng(11, 0, 0, Purpose::Test);
  RasterScratch rs;
  double px = 0;
  auto pixels = [&](const Instance& in) {
    rasterize_instance(*w.shapes[in.shape], in, w.pattern.width, w.pattern.height, rs, [&](int, int x0, int x1) { px += x1 - x0; });
  };
  for (auto& m : moves) {
    const auto i = static_cast<std::int32_t>(rng.below(static_cast<std::uint32_t>(w.pattern.instances.size())));
    Instance in = w.pattern.instances[static_cast<std::size_t>(i)];
    pixels(in);
    in.x += rng.normal(0, 2);
    in.y += rng.normal(0, 2);
    in.rotation[2] += rng.normal(0, 10);
    pixels(in);
    m.replaced.emplace_back(i, in);
  }
  touched_pixels = px / static_cast<double>(moves.size());
  return moves;
}

// W1 with instance ids, as an optimized pattern has them (in_motion scores changes of those).
bench::Workload w1_with_ids() {
  bench::Workload w = bench::w1();
  w.pattern.has_ids = true;
  for (std::size_t i = 0; i < w.pattern.instances.size(); ++i) w.pattern.instances[i].id = i;
  return w;
}

// mean_abs in T = 8 evenly sampled frames of the default motion over a 150-frame loop.
std::unique_ptr<InMotionObjective> w1_in_motion(const bench::Workload& w) {
  const AnimationOptions motion;
  return std::make_unique<InMotionObjective>(std::make_unique<MeanAbsDifference>(w.guide, w.shapes), guide_groups(w.guide, motion),
                                             motion, 150, in_motion_times(8, 150, InMotionObjective::Sampling::Even, 1));
}

}  // namespace

// Scores W1's 1024 moves in turn against `objective`'s reference state of W1.
static void score_moves(benchmark::State& state, const Objective& objective, const bench::Workload& w, double& px) {
  const auto scratch = objective.make_scratch();
  const auto ref = objective.make_reference(w.pattern, *scratch);
  const std::vector<ChangeSet> moves = w1_moves(w, px);
  std::size_t i = 0;
  for (auto _ : state) {
    const double z = objective.evaluate_change(*ref, w.pattern, moves[i++ & 1023], *scratch);
    benchmark::DoNotOptimize(z);
  }
}

static void BM_W1_IncrementalMove(benchmark::State& state) {
  const auto w = bench::w1();
  double px = 0;
  score_moves(state, MeanAbsDifference(w.guide, w.shapes), w, px);
  state.counters["touched_px"] = px;
  state.counters["ns_per_touched_px"] =
      benchmark::Counter(px * static_cast<double>(state.iterations()) * 1e-9, benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_W1_IncrementalMove)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

static void BM_W1_InMotionMove(benchmark::State& state) {
  const auto w = w1_with_ids();
  double px = 0;
  score_moves(state, *w1_in_motion(w), w, px);
}
BENCHMARK(BM_W1_InMotionMove)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

// The same moves applied to the state (what an accepted move costs).
static void BM_W1_ApplyMove(benchmark::State& state) {
  const auto w = bench::w1();
  MeanAbsDifference objective(w.guide, w.shapes);
  const auto scratch = objective.make_scratch();
  auto ref = objective.make_reference(w.pattern, *scratch);
  Pattern p = w.pattern;
  double px = 0;
  std::vector<ChangeSet> moves = w1_moves(w, px);
  std::size_t i = 0;
  for (auto _ : state) {
    ChangeSet& m = moves[i++ & 1023];
    // Move there and back, so the pattern stays W1 and the move list stays valid.
    ChangeSet back;
    back.replaced.emplace_back(m.replaced[0].first, p.instances[static_cast<std::size_t>(m.replaced[0].first)]);
    objective.apply_change(*ref, p, m, *scratch);
    apply_change(p, m);
    objective.apply_change(*ref, p, back, *scratch);
    apply_change(p, back);
  }
  state.SetItemsProcessed(2 * state.iterations());
}
BENCHMARK(BM_W1_ApplyMove)->Unit(benchmark::kMicrosecond);

// density, sigma 2 (13 taps): a one-instance move of W1 scored from its flips, and a full
// evaluation (render and blur the whole frame), which is what the loop paid before.
static void BM_W1_DensityMove(benchmark::State& state) {
  const auto w = bench::w1();
  double px = 0;
  score_moves(state, DensityObjective(w.guide, w.shapes, 2.0), w, px);
}
BENCHMARK(BM_W1_DensityMove)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

static void BM_W1_DensityFull(benchmark::State& state) {
  const auto w = bench::w1();
  DensityObjective objective(w.guide, w.shapes, 2.0);
  const auto scratch = objective.make_scratch();
  for (auto _ : state) benchmark::DoNotOptimize(objective.evaluate(w.pattern, *scratch));
}
BENCHMARK(BM_W1_DensityFull)->Unit(benchmark::kMicrosecond);

static void local_search_loop(benchmark::State& state, const bench::Workload& w, const Objective& objective) {
  const int threads = static_cast<int>(state.range(0));
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  LocalSearch::Options o;  // K = 128, greedy, disjoint moves accepted together
  LocalSearch strategy(o);
  Pattern pattern = w.pattern;
  std::int64_t iterations = 0, evaluations = 0;
  double z = 0;
  timespec cpu0{}, cpu1{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &cpu0);
  for (auto _ : state) {
    Budget b;
    b.max_iterations = 200;
    const RunSummary s = strategy.run(Problem{objective, w.guide, w.shapes, static_cast<std::uint64_t>(iterations + 1)},
                                      pattern, b, {});
    iterations += s.iterations;
    evaluations += s.evaluations - 1;
    z = s.z_final;
  }
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &cpu1);
  const double cpu_s = (cpu1.tv_sec - cpu0.tv_sec) + 1e-9 * (cpu1.tv_nsec - cpu0.tv_nsec);
  state.counters["evaluations_per_s"] = benchmark::Counter(static_cast<double>(evaluations), benchmark::Counter::kIsRate);
  state.counters["evaluations_per_cpu_s"] = static_cast<double>(evaluations) / cpu_s;
  state.counters["iterations_per_s"] = benchmark::Counter(static_cast<double>(iterations), benchmark::Counter::kIsRate);
  state.counters["instances"] = static_cast<double>(pattern.instances.size());
  state.counters["z"] = z;
  state.counters["z_over_zlb"] = z / objective.lower_bound();
}

static void BM_W1_LocalSearchLoop(benchmark::State& state) {
  const auto w = bench::w1();
  local_search_loop(state, w, MeanAbsDifference(w.guide, w.shapes));
}
BENCHMARK(BM_W1_LocalSearchLoop)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);

static void BM_W1_InMotionLoop(benchmark::State& state) {
  const auto w = w1_with_ids();
  local_search_loop(state, w, *w1_in_motion(w));
}
BENCHMARK(BM_W1_InMotionLoop)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);

}  // namespace lp
