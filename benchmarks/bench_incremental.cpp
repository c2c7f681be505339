// Incremental evaluation and the local-move loop (issue 14): on W1 (512x512, 300 instances of
// about 32 px), the score of a one-instance move from its pixels alone (target: at most 2 us
// median on one core; a full evaluation, BM_W1_RenderAndScore, is ~244 us), with ns per touched
// pixel; and local_search's candidate evaluations per second on 2 threads (target >= 1,000,000).
// The same move under density (sigma 2) beside density's full evaluation, which it replaces.
// Under in_motion (issue 25), T = 8 frames of the default motion around mean_abs: a move at most
// 8 x the one-frame move's median, the loop at least 1/8 of the one-frame loop's evaluations/s.
#include <benchmark/benchmark.h>

#include <time.h>

#include <cmath>

#include <tbb/global_control.h>

#include "benchmarks/workloads.h"
#include "framework/animate/guide_groups.h"
#include "framework/animate/in_motion_objective.h"
#include "framework/core/rng.h"
#include "framework/objective/density.h"
#include "framework/objective/density_kernels.h"
#include "framework/objective/density_pair_rows.h"
#include "framework/objective/mean_abs_difference.h"
#include "framework/render/raster.h"
#include "strategies/local_search/local_search.h"

namespace lp {

namespace {

using bench::w1_moves;

// W1 with instance ids, as an optimized pattern has them (in_motion scores changes of those).
bench::Workload w1_with_ids() {
  bench::Workload w = bench::w1();
  w.pattern.has_ids = true;
  for (std::size_t i = 0; i < w.pattern.instances.size(); ++i) w.pattern.instances[i].id = i;
  return w;
}

// mean_abs in T = 8 evenly sampled frames of `motion` (by default the default motion) over a
// 150-frame loop, with the pattern at rest weighted `rest_weight`.
// `motion_weight` above 0: with the visible-motion term (linear, floor 1).
std::unique_ptr<InMotionObjective> w1_in_motion(const bench::Workload& w, const AnimationOptions& motion = {},
                                                double rest_weight = 0.0, double motion_weight = 0.0) {
  auto term = motion_weight > 0.0
                  ? std::make_shared<VisibleMotionTerm>(w.shapes, w.guide.width, w.guide.height, motion_weight, 1.0)
                  : nullptr;
  return std::make_unique<InMotionObjective>(
      std::make_unique<MeanAbsDifference>(w.guide, w.shapes), guide_groups(w.guide, motion), motion, 150,
      in_motion_times(8, 150, InMotionObjective::Sampling::Even, 1), rest_weight, std::move(term));
}

// The mean over W1's 1024 moves of P: the pixels within r of the bounds of the pixels whose
// coverage flips (covered before and not after, or the reverse), clipped to the frame.
double density_move_pixels(const bench::Workload& w, int r) {
  const int width = w.pattern.width, height = w.pattern.height;
  std::vector<std::int32_t> count(static_cast<std::size_t>(width) * height, 0);
  RasterScratch rs;
  auto add = [&](const Instance& in, int d) {
    rasterize_instance(*w.shapes[in.shape], in, width, height, rs, [&](int y, int x0, int x1) {
      for (int x = x0; x < x1; ++x) count[static_cast<std::size_t>(y) * width + x] += d;
    });
  };
  for (const Instance& in : w.pattern.instances) add(in, 1);
  double px = 0, unused = 0;
  for (const ChangeSet& m : w1_moves(w, unused)) {
    const Instance& old = w.pattern.instances[static_cast<std::size_t>(m.replaced[0].first)];
    std::vector<std::int32_t> before = count;
    add(old, -1);
    add(m.replaced[0].second, 1);
    Footprint fb;
    for (int y = 0; y < height; ++y)
      for (int x = 0; x < width; ++x) {
        const std::size_t i = static_cast<std::size_t>(y) * width + x;
        if ((before[i] > 0) != (count[i] > 0)) fb.unite({x, y, x + 1, y + 1});
      }
    count.swap(before);
    if (fb.empty()) continue;
    px += double(std::min(width, fb.x1 + r) - std::max(0, fb.x0 - r)) *
          (std::min(height, fb.y1 + r) - std::max(0, fb.y0 - r));
  }
  return px / 1024.0;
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
  state.counters["ns_per_touched_px"] = benchmark::Counter(px * static_cast<double>(state.iterations()) * 1e-9,
                                                           benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_W1_IncrementalMove)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

static void BM_W1_InMotionMove(benchmark::State& state) {
  const auto w = w1_with_ids();
  double px = 0;
  score_moves(state, *w1_in_motion(w), w, px);
}
BENCHMARK(BM_W1_InMotionMove)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

// The same with rest_weight 0.2: the pattern at rest is a ninth base state.
static void BM_W1_InMotionMoveRestWeight(benchmark::State& state) {
  const auto w = w1_with_ids();
  double px = 0;
  score_moves(state, *w1_in_motion(w, {}, 0.2), w, px);
}
BENCHMARK(BM_W1_InMotionMoveRestWeight)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

// The same with the visible-motion term (motion_weight 8): each frame's follower posed and the
// change's pixels compared in both.
static void BM_W1_InMotionMoveMotionTerm(benchmark::State& state) {
  const auto w = w1_with_ids();
  double px = 0;
  score_moves(state, *w1_in_motion(w, {}, 0.0, 8.0), w, px);
}
BENCHMARK(BM_W1_InMotionMoveMotionTerm)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

// Where in_motion's move spends its time beyond 8 one-frame moves (benchmarks/RESULTS.md, issue
// 25): the one-frame move scored against 1 state 8 times or against 8 copies of it (arg), and
// in_motion's move with every sway amplitude zero, so its 8 frames are W1 itself.
static void BM_W1_MoveAgainstStates(benchmark::State& state) {
  const auto w = bench::w1();
  MeanAbsDifference objective(w.guide, w.shapes);
  const auto scratch = objective.make_scratch();
  const auto copies = static_cast<std::size_t>(state.range(0));
  std::vector<std::unique_ptr<ReferenceState>> refs;
  for (std::size_t k = 0; k < copies; ++k) refs.push_back(objective.make_reference(w.pattern, *scratch));
  double px = 0;
  const std::vector<ChangeSet> moves = w1_moves(w, px);
  std::size_t i = 0;
  for (auto _ : state) {
    const ChangeSet& m = moves[i++ & 1023];
    double z = 0;
    for (std::size_t k = 0; k < 8; ++k) z += objective.evaluate_change(*refs[k % copies], w.pattern, m, *scratch);
    benchmark::DoNotOptimize(z);
  }
}
BENCHMARK(BM_W1_MoveAgainstStates)
    ->Arg(1)
    ->Arg(8)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

static void BM_W1_InMotionMoveWithoutSway(benchmark::State& state) {
  const auto w = w1_with_ids();
  AnimationOptions motion;
  motion.group.range = 0;
  motion.instance.offset_range = 0;
  motion.instance.rotation_range = {0, 0, 0};
  double px = 0;
  score_moves(state, *w1_in_motion(w, motion), w, px);
}
BENCHMARK(BM_W1_InMotionMoveWithoutSway)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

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

// The same moves under the default sigma, 3 (19 taps).
static void BM_W1_DensityMoveSigma3(benchmark::State& state) {
  const auto w = bench::w1();
  double px = 0;
  score_moves(state, DensityObjective(w.guide, w.shapes, 3.0), w, px);
}
BENCHMARK(BM_W1_DensityMoveSigma3)->Unit(benchmark::kMicrosecond)->Repetitions(5)->ReportAggregatesOnly(true);

// The floor's kernels over a side x side block (out of line, so callgrind can count it alone):
// the column pass over every one of the 2r + 1 taps and the score, fused as a move runs them.
[[gnu::noinline]] static std::int64_t density_floor_pass(const std::int16_t* rows, std::ptrdiff_t pstride,
                                                         const density_kernels::TapPairTables& tables, int npairs,
                                                         const std::int32_t* target, const std::int32_t* blurred,
                                                         int side) {
  std::int64_t sum = 0;
  for (int t = 0; t < side; ++t) {
    const std::size_t at = std::size_t{200 + static_cast<std::size_t>(t)} * 512 + 200;
    sum += density_kernels::column_score_row(rows + (t / 2) * pstride, pstride, tables.get(0, (t & 1) != 0), npairs,
                                             target + at, blurred + at, side);
  }
  return sum;
}

// density's floor for W1's moves (benchmarks/RESULTS.md): per move, the P pixels whose blurred
// value it can change (its flips' bounds grown by r), each costing at least its 2r + 1 column
// taps and its score. Measured as the bare kernels over P pixels of a fixed row-blurred block,
// nothing else: arg = sigma.
static void BM_W1_DensityFloor(benchmark::State& state) {
  const double sigma = static_cast<double>(state.range(0));
  const auto w = bench::w1();
  const DensityObjective objective(w.guide, w.shapes, sigma);
  const int r = static_cast<int>(objective.taps().size() / 2);
  const double p = density_move_pixels(w, r);
  // A square block of about P pixels, rows blurred (as pair rows), scored against the guide's target.
  const int side = static_cast<int>(std::lround(std::sqrt(p)));
  const std::ptrdiff_t pstride = 2 * density_kernels::padded(side + density_kernels::kLanes16);
  std::vector<std::int16_t> rows(static_cast<std::size_t>(pstride) * ((side + 2 * r + 2) / 2), 0);
  for (std::size_t i = 0; i < rows.size(); ++i)
    rows[i] = static_cast<std::int16_t>((i * 2654435761u >> 20) % 8193) - 4096;
  std::vector<std::int32_t> blurred(objective.target().size(), 0);
  const density_kernels::TapPairTables tables(objective.taps());
  const int npairs = r + 1;  // 2r + 1 taps, from either row of a pair row
  for (auto _ : state)
    benchmark::DoNotOptimize(
        density_floor_pass(rows.data(), pstride, tables, npairs, objective.target().data(), blurred.data(), side));
  state.counters["P_px"] = p;
  state.counters["ns_per_px"] = benchmark::Counter(side * side * static_cast<double>(state.iterations()) * 1e-9,
                                                   benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_W1_DensityFloor)
    ->Arg(2)
    ->Arg(3)
    ->Unit(benchmark::kMicrosecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly(true);

static void BM_W1_DensityFull(benchmark::State& state) {
  const auto w = bench::w1();
  DensityObjective objective(w.guide, w.shapes, 2.0);
  const auto scratch = objective.make_scratch();
  for (auto _ : state) benchmark::DoNotOptimize(objective.evaluate(w.pattern, *scratch));
}
BENCHMARK(BM_W1_DensityFull)->Unit(benchmark::kMicrosecond);

// density's quality reference, z_ht (density_halftone.cpp): what a run pays once at its start, on
// W1's 512x512 guide; arg = sigma.
static void BM_DensityHalftone(benchmark::State& state) {
  const auto w = bench::w1();
  double z = 0;
  for (auto _ : state) {
    const DensityObjective objective(w.guide, w.shapes, static_cast<double>(state.range(0)));
    z = objective.halftone_z();
  }
  state.counters["z_ht"] = z;
}
BENCHMARK(BM_DensityHalftone)->Arg(2)->Arg(3)->Unit(benchmark::kMillisecond);

// `fresh`: every benchmark iteration is the same 200 loop iterations from W1 with the same seed,
// so the work timed does not depend on how far earlier iterations got (the default continues the
// last pattern, which is what a long run does, but its rate then depends on the machine's pace).
static void local_search_loop(benchmark::State& state, const bench::Workload& w, const Objective& objective,
                              bool fresh = false) {
  const int threads = static_cast<int>(state.range(0));
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  LocalSearch::Options o;  // K = 128, greedy, disjoint moves accepted together
  LocalSearch strategy(o);
  Pattern pattern = w.pattern;
  objective.quality_reference();  // made once per objective (in_motion's z_est: ~0.1 s), not per run
  std::int64_t iterations = 0, evaluations = 0;
  double z = 0;
  timespec cpu0{}, cpu1{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &cpu0);
  for (auto _ : state) {
    Budget b;
    b.max_iterations = 200;
    if (fresh) pattern = w.pattern;
    const std::uint64_t seed = fresh ? 1 : static_cast<std::uint64_t>(iterations + 1);
    const RunSummary s = strategy.run(Problem{objective, w.guide, w.shapes, seed}, pattern, b, {});
    iterations += s.iterations;
    evaluations += s.evaluations - 1;
    z = s.z_final;
  }
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &cpu1);
  const double cpu_s = (cpu1.tv_sec - cpu0.tv_sec) + 1e-9 * (cpu1.tv_nsec - cpu0.tv_nsec);
  state.counters["evaluations_per_s"] =
      benchmark::Counter(static_cast<double>(evaluations), benchmark::Counter::kIsRate);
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

// The loop target's pair at fixed work: 200 iterations from W1, seed 1, each time.
static void BM_W1_LocalSearchLoopFromW1(benchmark::State& state) {
  const auto w = w1_with_ids();
  local_search_loop(state, w, MeanAbsDifference(w.guide, w.shapes), true);
}
BENCHMARK(BM_W1_LocalSearchLoopFromW1)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);

static void BM_W1_InMotionLoopFromW1(benchmark::State& state) {
  const auto w = w1_with_ids();
  local_search_loop(state, w, *w1_in_motion(w), true);
}
BENCHMARK(BM_W1_InMotionLoopFromW1)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(3.0);

}  // namespace lp
