#pragma once
// The stochastic loop's steps that decide (stochastic_loop.cpp runs them; docs/strategies.md
// describes them): choose the best of the K scored candidates, then, with accept_disjoint, the
// other improving candidates that can be accepted beside it. Pure functions of the candidates'
// scores and changes, so each is tested alone (tests/loop_steps_test.cpp).
#include <cstdint>
#include <vector>

#include "framework/objective/change_set.h"
#include "framework/objective/objective.h"

namespace lp {

// One iteration's candidates, slot k for candidate k, reused across iterations for their capacity.
struct CandidateSlots {
  std::vector<ChangeSet> changes;
  std::vector<Pattern> patterns;  // whole candidates, built only when a change is evaluated whole
  std::vector<Footprint> touched;
  std::vector<char> whole;  // 1: evaluated whole (its footprint is the frame)
  std::vector<double> z;
  explicit CandidateSlots(int k) : changes(k), patterns(k), touched(k), whole(k, 0), z(k, 0.0) {}
  int size() const { return static_cast<int>(z.size()); }
};

struct Choice {
  int pick = 0;        // the lowest z; ties go to the lower index
  double z_max = 0.0;  // the highest z
};
Choice choose_best(const std::vector<double>& z);

// The candidates accepted together with `pick`: pick first, then every other candidate scored
// from its change that strictly improves on z_reference, in order of (z, k), whose footprint
// meets no taken one's and that changes no instance a taken one changes, while the instance
// count (from `instances`) stays within max_instances (0: no limit).
std::vector<int> disjoint_improvements(const CandidateSlots& c, int pick, double z_reference, std::size_t instances,
                                       std::int64_t max_instances);

}  // namespace lp
