// ceres_refine: Ceres Solver refines the scales (and optionally centres) of a given pattern.
//
// {"type": "ceres_refine", ...} in the config's "strategy" block. Its options, their defaults, ranges and
// meanings: `lightplan options strategy/ceres_refine` (docs/options.md), from the describe() in ceres_refine.h.
//
// The surrogate is described in soft_coverage.h. The stage finishes by itself (Ceres' iteration
// limit and tolerances); a budget's max_seconds becomes Ceres' max_solver_time_in_seconds and the
// artist's stop ends the solve after the current iteration. It evaluates the true z twice (input
// and result), reports one /iterations row and one row per Ceres iteration in
// /stages/<k>/ceres (docs/run-file-format.md). Deterministic: no random numbers.
#include "strategies/ceres_refine/ceres_refine.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <optional>

#include <ceres/ceres.h>

#include "framework/core/error.h"
#include "framework/core/json_reader.h"
#include "framework/optimize/rule_interrupt.h"
#include "framework/optimize/run_clock.h"

namespace lp {

namespace {

const std::vector<std::string> kLogColumns = {
    "iteration",           "cost",           "cost_change",       "gradient_max_norm", "step_norm",
    "trust_region_radius", "iteration_time", "step_is_successful"};

// One tile's residuals; parameter blocks per instance: scale [, centre (x, y)].
class TileCost final : public ceres::DynamicCostFunction {
 public:
  TileCost(const SoftModel& model, const SoftModel::Tile& tile, bool offsets, const std::vector<double>& x0,
           const std::vector<double>& y0, const std::vector<double>& s0)
      : model_(model), tile_(tile), offsets_(offsets), x0_(x0), y0_(y0), s0_(s0) {
    for (std::size_t j = 0; j < tile.instances.size(); ++j) {
      AddParameterBlock(1);
      if (offsets) AddParameterBlock(2);
    }
    SetNumResiduals((tile.x1 - tile.x0) * (tile.y1 - tile.y0));
  }
  bool Evaluate(double const* const* p, double* residuals, double** jacobians) const override {
    const std::size_t n = tile_.instances.size(), per = offsets_ ? 2 : 1;
    std::vector<double> s(n), x(n), y(n);
    std::vector<std::array<bool, 3>> inside(n);
    for (std::size_t j = 0; j < n; ++j) {
      const int i = tile_.instances[j];
      inside[j] = {clamp_scale(p[j * per][0], s0_[i], s[j]), !offsets_ || clamp_offset(p[j * per + 1][0], x0_[i], x[j]),
                   !offsets_ || clamp_offset(p[j * per + 1][1], y0_[i], y[j])};
      if (!offsets_) x[j] = x0_[i], y[j] = y0_[i];
    }
    const int rows = num_residuals();
    if (!jacobians) {
      tile_residuals(model_, tile_, s.data(), x.data(), y.data(), residuals, nullptr);
      return true;
    }
    jac_.resize(static_cast<std::size_t>(rows) * 3 * n);
    tile_residuals(model_, tile_, s.data(), x.data(), y.data(), residuals, jac_.data());
    for (std::size_t j = 0; j < n; ++j) {
      for (int r = 0; r < rows; ++r) {
        const double* d = jac_.data() + (static_cast<std::size_t>(r) * n + j) * 3;
        if (double* js = jacobians[j * per]) js[r] = inside[j][0] ? d[0] : 0.0;
        if (offsets_)
          if (double* jc = jacobians[j * per + 1])
            jc[2 * r] = inside[j][1] ? d[1] : 0.0, jc[2 * r + 1] = inside[j][2] ? d[2] : 0.0;
      }
    }
    return true;
  }

 private:
  const SoftModel& model_;
  const SoftModel::Tile& tile_;
  bool offsets_;
  // The limits that keep footprints valid are applied inside the cost (flat beyond them) rather
  // than as Ceres bounds: bounds make every step a projected line search, doubling the Jacobian
  // evaluations. The caller clamps the solution the same way.
  bool clamp_scale(double v, double s0, double& out) const {
    const double r = model_.settings.max_scale_change;
    out = std::clamp(v, s0 * (1.0 - r), s0 * (1.0 + r));
    return out == v;
  }
  bool clamp_offset(double v, double v0, double& out) const {
    const double m = model_.settings.max_offset;
    out = std::clamp(v, v0 - m, v0 + m);
    return out == v;
  }
  const std::vector<double>&x0_, &y0_, &s0_;
  mutable std::vector<double> jac_;  // Ceres evaluates one block per thread at a time
};

// The artist's stop inside Ceres' own loop: the budget's interrupt rule, asked after every Ceres
// iteration as before one of ours. (Its time limit is Ceres' own max_solver_time_in_seconds.)
class InterruptCallback final : public ceres::IterationCallback {
 public:
  explicit InterruptCallback(const std::atomic<bool>* flag) {
    if (flag) rule_.emplace(*flag);
  }
  ceres::CallbackReturnType operator()(const ceres::IterationSummary&) override {
    return rule_ && rule_->check(LoopState{}) ? ceres::SOLVER_TERMINATE_SUCCESSFULLY : ceres::SOLVER_CONTINUE;
  }

 private:
  std::optional<InterruptRule> rule_;
};

}  // namespace

ceres::Solver::Options CeresRefine::Options::solver_options(double max_seconds) const {
  ceres::Solver::Options o;
  o.max_num_iterations = solver.max_num_iterations;
  o.function_tolerance = solver.function_tolerance;
  o.gradient_tolerance = solver.gradient_tolerance;
  o.parameter_tolerance = solver.parameter_tolerance;
  o.initial_trust_region_radius = solver.initial_trust_region_radius;
  o.max_trust_region_radius = solver.max_trust_region_radius;
  o.min_trust_region_radius = solver.min_trust_region_radius;
  ceres::StringToLinearSolverType(solver.linear_solver_type, &o.linear_solver_type);
  ceres::StringToTrustRegionStrategyType(solver.trust_region_strategy_type, &o.trust_region_strategy_type);
  o.num_threads = solver.num_threads;
  if (max_seconds > 0) o.max_solver_time_in_seconds = max_seconds;
  o.logging_type = ceres::SILENT;
  o.minimizer_progress_to_stdout = false;
  return o;
}

std::string read_linear_solver_type(const OptionAt& at) {
  const std::string name = at.reader.string(at.key, "");
  ceres::LinearSolverType t;
  if (!ceres::StringToLinearSolverType(name, &t))
    at.fail("not a Ceres linear solver type (e.g. SPARSE_NORMAL_CHOLESKY, DENSE_QR, CGNR)");
  return name;
}

std::string read_trust_region_strategy_type(const OptionAt& at) {
  const std::string name = at.reader.string(at.key, "");
  ceres::TrustRegionStrategyType t;
  if (!ceres::StringToTrustRegionStrategyType(name, &t)) at.fail("must be LEVENBERG_MARQUARDT or DOGLEG");
  return name;
}

CeresRefine::Options CeresRefine::Options::from_json(const Json& block, const std::string& source,
                                                     const std::string& pointer) {
  Options o = read_options<Options>(block, source, pointer, {"type"});
  o.soft.max_offset = o.refine_offsets ? o.max_offset : 0.0;
  std::string why;
  if (block.contains("solver") && !o.solver_options(0.0).IsValid(&why))
    fail_input(source, pointer_join(pointer, "solver") + ": Ceres rejects these options: " + why);
  return o;
}

std::vector<LogSpec> CeresRefine::logs() const { return {{"ceres", kLogColumns}}; }

namespace {
// Ceres's iterations as rows of the "ceres" log (kLogColumns).
std::vector<double> log_rows(const ceres::Solver::Summary& cs) {
  std::vector<double> rows;
  for (const auto& it : cs.iterations)
    rows.insert(rows.end(), {double(it.iteration), it.cost, it.cost_change, it.gradient_max_norm, it.step_norm,
                             it.trust_region_radius, it.iteration_time_in_seconds, it.step_is_successful ? 1.0 : 0.0});
  return rows;
}
}  // namespace

RunSummary CeresRefine::run(const Problem& problem, Pattern& inout, const Budget& budget, const Observers& observers) {
  const RunClock& clock = budget.run_clock();
  const double t0 = clock.seconds();
  const auto scratch_owner = problem.objective.make_scratch();
  ObjectiveScratch& scratch = *scratch_owner;
  const double z_in = problem.objective.evaluate(inout, scratch);
  const std::size_t n = inout.instances.size();
  RunSummary summary;
  summary.z_initial = z_in;
  for (auto* o : observers)
    o->begin(
        RunInfo{name(), 1, problem.seed, z_in, static_cast<std::int64_t>(n), problem.objective.quality_reference()},
        inout);

  SoftModel model = build_soft_model(inout, problem.shapes, problem.guide, options_.soft);
  std::vector<double> scale(n), s0(n), x0(n), y0(n), xy(2 * n);
  for (std::size_t i = 0; i < n; ++i) {
    const Instance& in = inout.instances[i];
    scale[i] = s0[i] = in.scale, x0[i] = in.x, y0[i] = in.y, xy[2 * i] = in.x, xy[2 * i + 1] = in.y;
  }
  ceres::Problem cp;
  for (const auto& tile : model.tiles) {
    std::vector<double*> blocks;
    for (int i : tile.instances) {
      blocks.push_back(&scale[i]);
      if (options_.refine_offsets) blocks.push_back(&xy[2 * i]);
    }
    cp.AddResidualBlock(new TileCost(model, tile, options_.refine_offsets, x0, y0, s0), nullptr, blocks);
  }
  ceres::Solver::Options so = options_.solver_options(budget.max_seconds);
  InterruptCallback stop(budget.interrupt);
  so.callbacks.push_back(&stop);
  std::string why;
  if (!so.IsValid(&why)) throw InputError("ceres_refine: Ceres rejects its options: " + why);
  ceres::Solver::Summary cs;
  if (cp.NumResidualBlocks() > 0) ceres::Solve(so, &cp, &cs);

  const std::vector<double> rows = log_rows(cs);
  for (auto* o : observers) o->on_log(0, 0, rows);

  Pattern refined = inout;
  const double r = options_.soft.max_scale_change, m = options_.soft.max_offset;
  for (std::size_t i = 0; i < n; ++i) {
    Instance& in = refined.instances[i];
    in.scale = std::clamp(scale[i], s0[i] * (1.0 - r), s0[i] * (1.0 + r));
    if (!options_.refine_offsets) continue;
    in.x = std::clamp(xy[2 * i], x0[i] - m, x0[i] + m);
    in.y = std::clamp(xy[2 * i + 1], y0[i] - m, y0[i] + m);
  }
  const double z_out = problem.objective.evaluate(refined, scratch);
  const bool keep = z_out <= z_in;
  if (keep) inout.instances = std::move(refined.instances);
  IterationRecord rec;
  rec.iteration = 0;
  rec.evaluations = 2;
  rec.z_min = rec.z_max = z_out;
  rec.z_reference = keep ? z_out : z_in;
  rec.accepted = keep;
  rec.instances = static_cast<std::int32_t>(n);
  rec.z_candidates = std::span<const double>(&z_out, 1);
  rec.wall_s = clock.seconds() - t0;
  bool observer_stop = false;
  for (auto* o : observers) observer_stop |= o->on_iteration(rec, inout) == Action::Stop;

  summary.iterations = 1;
  summary.evaluations = 2;
  summary.accepted = keep ? 1 : 0;
  summary.z_final = rec.z_reference;
  summary.instances = static_cast<std::int64_t>(n);
  summary.reason = StopReason::Finished;
  if (budget.interrupt && budget.interrupt->load()) summary.reason = StopReason::Interrupted;
  else if (observer_stop) summary.reason = StopReason::ObserverStop;
  else if (budget.z0 > 0 && summary.z_final <= budget.z0) summary.reason = StopReason::Converged;
  else if (budget.max_seconds > 0 && cs.termination_type == ceres::NO_CONVERGENCE &&
           cs.total_time_in_seconds >= budget.max_seconds)
    summary.reason = StopReason::TimeLimit;
  summary.wall_s = clock.seconds() - t0;
  for (auto* o : observers) o->end(summary, inout);
  return summary;
}

}  // namespace lp
