// pipeline: a list of strategy blocks run in order. Budget keys allowed in any stage's block (and
// in a single strategy block): max_seconds, max_iterations, max_evaluations (0 = none). In a list,
// every stage needs one of them unless its strategy finishes by itself (ceres_refine); the root
// "stop" block's limits apply to the whole run and cap each stage with what is left.
// A stage that converges (z <= z0), is interrupted or is stopped by an observer ends the run.
#include "strategies/pipeline/pipeline.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "framework/core/error.h"

namespace lp {

namespace {

using Clock = std::chrono::steady_clock;

// Presents one stage's run to the pipeline's observers as part of the whole: iteration,
// evaluation and time counters continue, the stage is named, columns land in the union's places.
class StageObserver final : public Observer {
 public:
  StageObserver(const Observers& outer, std::int32_t stage, const std::vector<int>& column_map, int union_columns,
                std::int64_t iterations_before, std::int64_t evaluations_before, double wall_before,
                const RunInfo* first_info)
      : outer_(outer), stage_(stage), map_(column_map), columns_(static_cast<std::size_t>(union_columns)),
        it0_(iterations_before), ev0_(evaluations_before), wall0_(wall_before), first_info_(first_info) {}

  void begin(const RunInfo& info, const Pattern& initial) override {
    if (first_info_) {
      RunInfo whole = *first_info_;
      whole.z_initial = info.z_initial;
      whole.instances_initial = info.instances_initial;
      for (auto* o : outer_) o->begin(whole, initial);
    }
    for (auto* o : outer_) o->on_stage(stage_, it0_);
    z_initial_ = info.z_initial;
  }
  Action on_iteration(const IterationRecord& r, const Pattern& reference) override {
    IterationRecord w = r;
    w.iteration += it0_;
    w.evaluations += ev0_;
    w.wall_s += wall0_;
    w.stage = stage_;
    std::fill(columns_.begin(), columns_.end(), std::numeric_limits<double>::quiet_NaN());
    for (std::size_t c = 0; c < r.columns.size() && c < map_.size(); ++c) columns_[map_[c]] = r.columns[c];
    w.columns = columns_;
    Action a = Action::Continue;
    for (auto* o : outer_)
      if (o->on_iteration(w, reference) == Action::Stop) a = Action::Stop;
    return a;
  }
  void on_log(std::int32_t, int log, std::span<const double> values) override {
    for (auto* o : outer_) o->on_log(stage_, log, values);
  }
  double z_initial() const { return z_initial_; }

 private:
  const Observers& outer_;
  std::int32_t stage_;
  const std::vector<int>& map_;
  std::vector<double> columns_;
  std::int64_t it0_, ev0_;
  double wall0_;
  const RunInfo* first_info_;
  double z_initial_ = 0.0;
};

// What is left of a limit (0 = none) after `used`; <= 0 means it is spent.
template <class T>
T left(T limit, T used) {
  return limit > 0 ? limit - used : 0;
}
template <class T>
T tighter(T stage, T rest) {
  if (stage <= 0) return rest;
  if (rest <= 0) return stage;
  return std::min(stage, rest);
}

}  // namespace

StageBudget read_stage_budget(Json& block, const std::string& source, const std::string& pointer) {
  StageBudget b;
  if (!block.is_object()) return b;
  ObjectReader r(block, source, pointer);
  if (r.has("max_seconds")) {
    b.max_seconds = r.number("max_seconds");
    if (!(b.max_seconds >= 0.0)) r.fail("max_seconds", "must be >= 0 (0: no limit)");
  }
  for (auto [key, field] : {std::pair{"max_iterations", &b.max_iterations}, {"max_evaluations", &b.max_evaluations}}) {
    if (!r.has(key)) continue;
    *field = r.integer(key);
    if (*field < 0) r.fail(key, "must be >= 0 (0: no limit)");
  }
  for (const char* k : {"max_seconds", "max_iterations", "max_evaluations"}) block.erase(k);
  return b;
}

Pipeline::Pipeline(std::vector<Stage> stages) : stages_(std::move(stages)) {
  for (const auto& s : stages_)
    for (const auto& c : s.strategy->columns())
      if (std::find(columns_.begin(), columns_.end(), c) == columns_.end()) columns_.push_back(c);
}

bool Pipeline::needs_residual() const {
  return std::any_of(stages_.begin(), stages_.end(), [](const Stage& s) { return s.strategy->needs_residual(); });
}

std::string Pipeline::name() const {
  std::string n;
  for (const auto& s : stages_) {
    if (!n.empty()) n += '+';
    n += s.strategy->name();
  }
  return n;
}

int Pipeline::candidates() const {
  int k = 1;
  for (const auto& s : stages_) k = std::max(k, s.strategy->candidates());
  return k;
}

RunLayout Pipeline::layout() const {
  RunLayout l;
  l.columns = columns_;
  for (const auto& s : stages_) l.stages.push_back({s.strategy->name(), s.options_json, s.strategy->logs()});
  return l;
}

RunSummary Pipeline::run(const Problem& problem, Pattern& inout, const Budget& budget, const Observers& observers) {
  const auto t0 = Clock::now();
  RunSummary total;
  total.reason = StopReason::Finished;
  const RunInfo info{name(), candidates(), problem.seed, 0.0, 0};
  bool begun = false;
  for (std::size_t k = 0; k < stages_.size(); ++k) {
    const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
    Budget b = budget;
    const StageBudget& own = stages_[k].budget;
    b.max_seconds = tighter(own.max_seconds, left(budget.max_seconds, wall));
    b.max_iterations = tighter(own.max_iterations, left(budget.max_iterations, total.iterations));
    b.max_evaluations = tighter(own.max_evaluations, left(budget.max_evaluations, total.evaluations));
    if (k > 0 && ((budget.max_seconds > 0 && b.max_seconds <= 0) || (budget.max_iterations > 0 && b.max_iterations <= 0) ||
                  (budget.max_evaluations > 0 && b.max_evaluations <= 0)))
      break;  // the whole run's budget is spent: later stages do not run
    std::vector<int> map;
    for (const auto& c : stages_[k].strategy->columns())
      map.push_back(static_cast<int>(std::find(columns_.begin(), columns_.end(), c) - columns_.begin()));
    StageObserver adapter(observers, static_cast<std::int32_t>(k), map, static_cast<int>(columns_.size()),
                          total.iterations, total.evaluations, wall, begun ? nullptr : &info);
    begun = true;
    const RunSummary s = stages_[k].strategy->run(problem, inout, b, {&adapter});
    if (k == 0) total.z_initial = s.z_initial;
    total.iterations += s.iterations;
    total.evaluations += s.evaluations;
    total.accepted += s.accepted;
    total.z_final = s.z_final;
    total.instances = s.instances;
    total.reason = s.reason;
    if (s.reason == StopReason::Converged || s.reason == StopReason::Interrupted || s.reason == StopReason::ObserverStop)
      break;
  }
  total.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
  for (auto* o : observers) o->end(total, inout);
  return total;
}

}  // namespace lp
