// pipeline: a list of strategy blocks run in order. Budget keys allowed in any stage's block (and
// in a single strategy block): max_seconds, max_iterations, max_evaluations (0 = none). In a list,
// every stage needs one of them unless its strategy finishes by itself (ceres_refine); the root
// "stop" block's limits apply to the whole run and cap each stage with what is left
// (budget_for_part, framework/optimize/budget.h): once one is used up, later stages do not run,
// whatever their own limits.
// A stage that converges (z <= z0), is interrupted or is stopped by an observer ends the run; one
// that stalls (the root's "converge" rule, applied to a stage without an iteration or evaluation
// limit of its own) ends only itself, and the next stage starts from its best pattern.
#include "strategies/pipeline/pipeline.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "framework/core/error.h"
#include "framework/core/option_collector.h"
#include "framework/core/option_reader.h"
#include "framework/optimize/run_clock.h"

namespace lp {

namespace {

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

}  // namespace

Budget read_stage_budget(Json& block, const std::string& source, const std::string& pointer) {
  Budget b;
  if (!block.is_object()) return b;
  OptionReader r(block, source, pointer);  // the strategy's own reader refuses the keys left
  StageLimits limits;
  limits.describe(r);
  for (const char* k : kLimitKeys) block.erase(k);
  return limits.budget;
}

std::vector<SectionSpec> stage_budget_sections() {
  return collect_sections<StageLimits>(
      {.id = "strategy/budget",
       .pointer = "/strategy",
       .title = "A stage's budget",
       .help =
           "Keys any strategy block takes (each stage of a list too); the root \"stop\" caps them with what is left. "
           "In a list every stage needs one unless its strategy finishes by itself."});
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
  const RunClock& clock = budget.run_clock();
  const double t0 = clock.seconds();
  RunSummary total;
  total.reason = StopReason::Finished;
  const RunInfo info{name(), candidates(), problem.seed, 0.0, 0, problem.objective.quality_reference()};
  bool begun = false;
  for (std::size_t k = 0; k < stages_.size(); ++k) {
    // The first stage starts with the whole budget; a later one gets what is left, or does not run.
    const BudgetUse used = k == 0 ? BudgetUse{} : BudgetUse{clock.seconds() - t0, total.iterations, total.evaluations};
    const std::optional<Budget> b = budget_for_part(budget, stages_[k].budget, used);
    if (!b) break;
    std::vector<int> map;
    for (const auto& c : stages_[k].strategy->columns())
      map.push_back(static_cast<int>(std::find(columns_.begin(), columns_.end(), c) - columns_.begin()));
    StageObserver adapter(observers, static_cast<std::int32_t>(k), map, static_cast<int>(columns_.size()),
                          used.iterations, used.evaluations, used.seconds, begun ? nullptr : &info);
    begun = true;
    const RunSummary s = stages_[k].strategy->run(problem, inout, *b, {&adapter});
    if (k == 0) total.z_initial = s.z_initial;
    total.iterations += s.iterations;
    total.evaluations += s.evaluations;
    total.accepted += s.accepted;
    total.z_final = s.z_final;
    total.instances = s.instances;
    total.reason = s.reason;
    if (s.reason == StopReason::Converged || s.reason == StopReason::Interrupted ||
        s.reason == StopReason::ObserverStop)
      break;
  }
  total.wall_s = clock.seconds() - t0;
  for (auto* o : observers) o->end(total, inout);
  return total;
}

}  // namespace lp
