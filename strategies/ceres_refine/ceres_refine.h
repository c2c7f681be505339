#pragma once
// Local refinement of a given pattern's continuous parameters by Ceres Solver: every instance's
// scale (and optionally its centre) by nonlinear least squares on a smooth surrogate of z
// (soft_coverage.h). The true z of the result is measured and the refinement kept only if z did
// not rise. Options: `lightplan options strategy/ceres_refine`.
#include <string>

#include <ceres/solver.h>

#include "framework/core/json_reader.h"
#include "framework/core/option_reader.h"
#include "framework/optimize/strategy.h"
#include "strategies/ceres_refine/soft_coverage.h"

namespace lp {

// A Ceres enum's name, checked by Ceres (which ignores case); InputError naming the field.
std::string read_linear_solver_type(const OptionAt& at);
std::string read_trust_region_strategy_type(const OptionAt& at);

class CeresRefine final : public Strategy {
 public:
  // Ceres' own options, under "solver" (names as in ceres::Solver::Options).
  struct SolverOptions {
    int max_num_iterations = 50;
    double function_tolerance = 1e-6, gradient_tolerance = 1e-10, parameter_tolerance = 1e-8;
    double initial_trust_region_radius = 1e4, max_trust_region_radius = 1e16, min_trust_region_radius = 1e-32;
    std::string linear_solver_type = "SPARSE_NORMAL_CHOLESKY";
    std::string trust_region_strategy_type = "LEVENBERG_MARQUARDT";
    int num_threads = 1;

    // Ranges and names are Ceres' to check (Solver::Options::IsValid, StringTo...), with its message.
    template <class V>
    void describe(V& v) {
      constexpr Range kAnyInt{-(1 << 30), 1 << 30};
      v.integer("max_num_iterations", max_num_iterations, kAnyInt, "Ceres' iteration limit");
      v.number("function_tolerance", function_tolerance, any_value(),
               "stop when the cost changes by less than this, relatively");
      v.number("gradient_tolerance", gradient_tolerance, any_value(),
               "stop when the projected gradient is this small, relatively");
      v.number("parameter_tolerance", parameter_tolerance, any_value(), "stop when the step is this small, relatively");
      v.number("initial_trust_region_radius", initial_trust_region_radius, any_value(),
               "trust region radius to start with");
      v.number("max_trust_region_radius", max_trust_region_radius, any_value(), "largest trust region radius");
      v.number("min_trust_region_radius", min_trust_region_radius, any_value(),
               "stop when the trust region is smaller");
      v.custom({.key = "linear_solver_type",
                .type = OptionType::Choice,
                .default_value = linear_solver_type,
                .choices = {"DENSE_NORMAL_CHOLESKY", "DENSE_QR", "SPARSE_NORMAL_CHOLESKY", "DENSE_SCHUR",
                            "SPARSE_SCHUR", "ITERATIVE_SCHUR", "CGNR"},
                .help = "Ceres' linear solver (any case)"},
               [&](const Json&, const OptionAt& at) { linear_solver_type = read_linear_solver_type(at); });
      v.custom(
          {.key = "trust_region_strategy_type",
           .type = OptionType::Choice,
           .default_value = trust_region_strategy_type,
           .choices = {"LEVENBERG_MARQUARDT", "DOGLEG"},
           .help = "Ceres' trust region strategy (any case)"},
          [&](const Json&, const OptionAt& at) { trust_region_strategy_type = read_trust_region_strategy_type(at); });
      v.integer("num_threads", num_threads, kAnyInt,
                "threads of Ceres' evaluation; > 1 sums costs in thread order, so runs are no longer bit-identical");
    }
  };

  struct Options {
    bool refine_offsets = false;
    SoftSettings soft;        // downsample, blur, max_scale_change, epsilon, tile; max_offset from below
    double max_offset = 4.0;  // with refine_offsets (soft.max_offset is 0 without)
    SolverOptions solver;

    template <class V>
    void describe(V& v) {
      v.boolean("refine_offsets", refine_offsets, "also move centres, each within max_offset of where it started");
      v.integer("downsample", soft.downsample, Range{1, 64},
                "f: the surrogate works on f x f blocks (the guide's block means)");
      v.number("blur", soft.blur, Range{0, 64},
               "Gaussian sigma added to the block filter, so coverage changes smoothly with scale", {.unit = "pixels"});
      v.number("max_scale_change", soft.max_scale_change, open_range(0, 1), "every scale stays within s0 (1 +/- this)");
      v.number("max_offset", max_offset, Range{0, 1024}, "with refine_offsets, |x - x0| and |y - y0| stay within this",
               {.unit = "pixels"});
      v.number("epsilon", soft.epsilon, open_closed(0, 1),
               "residual = sqrt(e + epsilon): keeps the square root differentiable");
      v.integer("tile", soft.tile, Range{1, 256}, "residual blocks are tile x tile reduced pixels");
      v.object("solver", solver,
               "ceres::Solver::Options by their Ceres names; values Ceres rejects are errors with its message");
    }
    // The Ceres options for a run limited to `max_seconds` (0: none).
    ceres::Solver::Options solver_options(double max_seconds) const;
    static Options from_json(const Json& block, const std::string& source, const std::string& pointer);
  };

  explicit CeresRefine(Options options) : options_(std::move(options)) {}
  std::string name() const override { return "ceres_refine"; }
  int candidates() const override { return 1; }
  bool finishes_by_itself() const override { return true; }
  std::vector<LogSpec> logs() const override;
  const Options& options() const { return options_; }
  // One /iterations row (the refined pattern is the one candidate); Ceres' iterations go to log 0.
  RunSummary run(const Problem& problem, Pattern& inout, const Budget& budget, const Observers& observers) override;

 private:
  Options options_;
};

}  // namespace lp
