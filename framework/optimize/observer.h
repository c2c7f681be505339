#pragma once
// Watchers of a run (like ensmallen callbacks, Ceres IterationCallback): told when it begins,
// after every iteration, and when it ends; any of them may ask it to stop.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "framework/pattern/pattern.h"

namespace lp {

enum class Action { Continue, Stop };

// Why a run ended. Converged/TimeLimit/IterationLimit/EvaluationLimit are a finished run
// ("done" in the run file); Interrupted (signal) and ObserverStop are "stopped".
enum class StopReason { Converged, TimeLimit, IterationLimit, EvaluationLimit, Interrupted, ObserverStop };
const char* stop_reason_name(StopReason r);
bool stop_reason_is_done(StopReason r);

struct RunInfo {
  std::string strategy;
  int candidates = 0;
  std::uint64_t seed = 0;
  double z_initial = 0.0;
  std::int64_t instances_initial = 0;
};

// One iteration, as one row of the run file's /iterations tables.
struct IterationRecord {
  std::int64_t iteration = 0;     // 0-based
  std::int64_t evaluations = 0;   // cumulative objective evaluations, the initial one included
  double z_min = 0.0, z_max = 0.0;
  double z_reference = 0.0;       // after this iteration's accept/reject
  double wall_s = 0.0;            // since the run began
  bool accepted = false;
  std::int32_t instances = 0;     // in the reference, after accept/reject
  std::span<const double> z_candidates;  // one per candidate, in candidate order
};

struct RunSummary {
  StopReason reason = StopReason::IterationLimit;
  std::int64_t iterations = 0, evaluations = 0, accepted = 0;
  double z_initial = 0.0, z_final = 0.0, wall_s = 0.0;
  std::int64_t instances = 0;
  std::string brief() const;  // one line for the terminal
};

class Observer {
 public:
  virtual ~Observer() = default;
  virtual void begin(const RunInfo&, const Pattern& /*initial*/) {}
  virtual Action on_iteration(const IterationRecord&, const Pattern& /*reference*/) { return Action::Continue; }
  virtual void end(const RunSummary&, const Pattern& /*best*/) {}
};

using Observers = std::vector<Observer*>;

}  // namespace lp
