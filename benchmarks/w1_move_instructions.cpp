// For callgrind: scores each of W1's 1024 one-instance moves (bench::w1_moves) exactly N times
// under mean_abs (with `in_motion`, under BM_W1_InMotionMove's in_motion around it: T = 8 frames
// of the default motion, toggle 'lp::InMotionObjective::evaluate_change*'),
// or with `apply` applies each there and back N times (BM_W1_ApplyMove's calls),
// so an instruction count per call is exact and the same calls in every tree (Google Benchmark's
// iteration counts stop part-way through the 1024 and differ run to run):
//   valgrind --tool=callgrind --LL=1048576,8,64
//     --toggle-collect='lp::MeanAbsDifference::evaluate_change*' lightplan_w1_move_instructions 4
// (one command line)
// then the collected Ir / (1024 N) (for apply: toggle apply_change*, Ir / (2048 N)). Prints the
// sum of the scores (or the final z), the same in every tree.
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "benchmarks/workloads.h"
#include "framework/animate/guide_groups.h"
#include "framework/animate/in_motion_objective.h"
#include "framework/objective/mean_abs_difference.h"

namespace {

// BM_W1_InMotionMove's moves, each scored `rounds` times; returns the sum of the scores.
double score_in_motion(int rounds) {
  lp::bench::Workload w = lp::bench::w1();
  w.pattern.has_ids = true;
  for (std::size_t i = 0; i < w.pattern.instances.size(); ++i) w.pattern.instances[i].id = i;
  double px = 0;
  const std::vector<lp::ChangeSet> moves = lp::bench::w1_moves(w, px);
  const lp::AnimationOptions motion;
  const lp::InMotionObjective objective(std::make_unique<lp::MeanAbsDifference>(w.guide, w.shapes),
                                        lp::guide_groups(w.guide, motion), motion, 150,
                                        lp::in_motion_times(8, 150, lp::InMotionObjective::Sampling::Even, 1));
  const auto scratch = objective.make_scratch();
  const auto ref = objective.make_reference(w.pattern, *scratch);
  double sum = 0;
  for (int r = 0; r < rounds; ++r)
    for (const lp::ChangeSet& m : moves) sum += objective.evaluate_change(*ref, w.pattern, m, *scratch);
  return sum;
}

}  // namespace

int main(int argc, char** argv) {
  const int rounds = argc > 1 ? std::atoi(argv[1]) : 4;
  if (argc > 2 && std::strcmp(argv[2], "in_motion") == 0) {
    const double sum = score_in_motion(rounds);
    std::printf("%d in_motion moves, result %.17g\n", rounds * 1024, sum);
    return 0;
  }
  const bool apply = argc > 2 && std::strcmp(argv[2], "apply") == 0;
  const lp::bench::Workload w = lp::bench::w1();
  double px = 0;
  const std::vector<lp::ChangeSet> moves = lp::bench::w1_moves(w, px);
  const lp::MeanAbsDifference objective(w.guide, w.shapes);
  const auto scratch = objective.make_scratch();
  const auto ref = objective.make_reference(w.pattern, *scratch);
  double sum = 0;
  lp::Pattern p = w.pattern;
  for (int r = 0; r < rounds; ++r)
    for (const lp::ChangeSet& m : moves) {
      if (!apply) {
        sum += objective.evaluate_change(*ref, w.pattern, m, *scratch);
        continue;
      }
      lp::ChangeSet back;
      back.replaced.emplace_back(m.replaced[0].first, p.instances[static_cast<std::size_t>(m.replaced[0].first)]);
      objective.apply_change(*ref, p, m, *scratch);
      lp::apply_change(p, m);
      objective.apply_change(*ref, p, back, *scratch);
      lp::apply_change(p, back);
      sum = ref->z;
    }
  std::printf("%d %s, result %.17g\n", rounds * static_cast<int>(moves.size()), apply ? "moves applied" : "moves", sum);
  return 0;
}
