// For callgrind: scores each of W1's 1024 one-instance moves (bench::w1_moves) exactly N times
// under mean_abs, so an instruction count per move is exact and the same calls in every tree
// (Google Benchmark's iteration counts stop part-way through the 1024 and differ run to run):
//   valgrind --tool=callgrind --LL=1048576,8,64 \
//     --toggle-collect='lp::MeanAbsDifference::evaluate_change*' lightplan_w1_move_instructions 4
// then the collected Ir / (1024 N). Prints the sum of the scores, the same in every tree.
#include <cstdio>
#include <cstdlib>

#include "benchmarks/workloads.h"
#include "framework/objective/mean_abs_difference.h"

int main(int argc, char** argv) {
  const int rounds = argc > 1 ? std::atoi(argv[1]) : 4;
  const lp::bench::Workload w = lp::bench::w1();
  double px = 0;
  const std::vector<lp::ChangeSet> moves = lp::bench::w1_moves(w, px);
  const lp::MeanAbsDifference objective(w.guide, w.shapes);
  const auto scratch = objective.make_scratch();
  const auto ref = objective.make_reference(w.pattern, *scratch);
  double sum = 0;
  for (int r = 0; r < rounds; ++r)
    for (const lp::ChangeSet& m : moves) sum += objective.evaluate_change(*ref, w.pattern, m, *scratch);
  std::printf("%d moves, score sum %.17g\n", rounds * static_cast<int>(moves.size()), sum);
  return 0;
}
