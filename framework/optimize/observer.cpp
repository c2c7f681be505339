#include "framework/optimize/observer.h"

#include <cstdio>

namespace lp {

const char* stop_reason_name(StopReason r) {
  switch (r) {
    case StopReason::Converged:
      return "converged (z <= z0)";
    case StopReason::TimeLimit:
      return "time limit";
    case StopReason::IterationLimit:
      return "iteration limit";
    case StopReason::EvaluationLimit:
      return "evaluation limit";
    case StopReason::Interrupted:
      return "interrupted";
    case StopReason::ObserverStop:
      return "stopped by an observer";
    case StopReason::Finished:
      return "finished";
    case StopReason::Stalled:
      return "converged (no improvement)";
  }
  return "?";
}

bool stop_reason_is_done(StopReason r) { return r != StopReason::Interrupted && r != StopReason::ObserverStop; }

std::string RunSummary::brief() const {
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "%s after %lld iterations (%lld evaluations, %lld accepted) in %.1f s: z %.6f -> %.6f, %lld instances",
                stop_reason_name(reason), static_cast<long long>(iterations), static_cast<long long>(evaluations),
                static_cast<long long>(accepted), wall_s, z_initial, z_final, static_cast<long long>(instances));
  return buf;
}

}  // namespace lp
