#pragma once
// Watchers of a run (like ensmallen callbacks, Ceres IterationCallback): told when it begins,
// after every iteration, and when it ends; any of them may ask it to stop.
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "framework/objective/objective.h"
#include "framework/pattern/pattern.h"

namespace lp {

enum class Action { Continue, Stop };

// Why a run ended. Converged/TimeLimit/IterationLimit/EvaluationLimit/Finished/Stalled are a
// finished run ("done" in the run file); Interrupted (signal) and ObserverStop are "stopped".
// Finished is a strategy that ends by itself (a local refinement that has converged or used its
// iterations). Converged is the paper's z <= z0, named "converged (z <= z0)" as run files have
// always recorded it; Stalled is the convergence rule (rule_stalled.h), "converged (no
// improvement)": a stage that stalls ends only itself, one that reaches z0 ends the pipeline.
enum class StopReason {
  Converged,
  TimeLimit,
  IterationLimit,
  EvaluationLimit,
  Interrupted,
  ObserverStop,
  Finished,
  Stalled
};
const char* stop_reason_name(StopReason r);
bool stop_reason_is_done(StopReason r);

// What a run reports beyond the common /iterations columns, declared before it starts: the run
// file creates every dataset before it switches to SWMR, so nothing can be added later.
// A log is a table a stage appends rows of float64 columns to (Ceres' iteration summaries).
struct LogSpec {
  std::string name;
  std::vector<std::string> columns;
};
struct StageSpec {
  std::string type;          // the strategy's name
  std::string options_json;  // its config block as given
  std::vector<LogSpec> logs;
};
struct RunLayout {
  std::vector<std::string> columns;  // extra float64 per-iteration columns, /iterations/<name>
  std::vector<StageSpec> stages;     // at least one
};

struct RunInfo {
  std::string strategy;
  int candidates = 0;
  std::uint64_t seed = 0;
  double z_initial = 0.0;
  std::int64_t instances_initial = 0;
  QualityReference reference;  // what the objective's z is read against (objective.h; NaN: none)
};

// One iteration, as one row of the run file's /iterations tables.
struct IterationRecord {
  std::int64_t iteration = 0;    // 0-based
  std::int64_t evaluations = 0;  // cumulative objective evaluations, the initial one included
  double z_min = 0.0, z_max = 0.0;
  double z_reference = 0.0;  // after this iteration's accept/reject
  double wall_s = 0.0;       // since the run began
  bool accepted = false;
  std::int32_t instances = 0;            // in the reference, after accept/reject
  std::span<const double> z_candidates;  // one per candidate, in candidate order
  std::int32_t stage = 0;                // pipeline stage, 0-based
  // One value per column the strategy declared (Strategy::columns(), or RunLayout::columns once
  // a pipeline has merged them), in that order; NaN where this stage has no value.
  std::span<const double> columns;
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
  // A pipeline stage begins; its first /iterations row will be `first_iteration`.
  virtual void on_stage(std::int32_t /*stage*/, std::int64_t /*first_iteration*/) {}
  // Rows for log `log` (an index into StageSpec::logs) of `stage`: `values` holds whole rows of
  // that log's columns, row-major.
  virtual void on_log(std::int32_t /*stage*/, int /*log*/, std::span<const double> /*values*/) {}
};

using Observers = std::vector<Observer*>;

}  // namespace lp
