#pragma once
// What the run file's cap tests feed RunFileCap (framework/track/run_file_cap.h) and what they
// hold it to, without a clock: records at a given wall time, and the cap's allowance then.
#include <cstdint>

#include "framework/optimize/observer.h"

namespace lp::test {

// Iteration i at wall_s, of a pattern of 40 instances.
inline IterationRecord cap_model_record(std::int64_t i, double wall_s, bool accepted = false) {
  IterationRecord r;
  r.iteration = i;
  r.wall_s = wall_s;
  r.instances = 40;
  r.accepted = accepted;
  return r;
}

// `share` of what a cap of mb_per_min allows after wall_s, 1 MB of slack included.
inline double cap_model_allowed(double mb_per_min, double wall_s, double share = 1.0) {
  return share * 1e6 * (1.0 + mb_per_min * wall_s / 60.0);
}

// What the cap keeps for the end of a run of 40 instances (run_file_cap.cpp): /pattern/final's
// one chunk of 1,024 rows of 64 bytes (the caps these tests begin, no ids), and 128 KB.
constexpr double kCapModelClosing = 131072.0 + 64.0 * 1024;

}  // namespace lp::test
