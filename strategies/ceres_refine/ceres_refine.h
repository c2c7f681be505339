#pragma once
// Local refinement of a given pattern's continuous parameters by Ceres Solver: every instance's
// scale (and optionally its centre) by nonlinear least squares on a smooth surrogate of z
// (soft_coverage.h). The true z of the result is measured and the refinement kept only if z did
// not rise. Options and their defaults are documented at the top of ceres_refine.cpp.
#include <string>

#include <ceres/solver.h>

#include "framework/core/json_reader.h"
#include "framework/optimize/strategy.h"
#include "strategies/ceres_refine/soft_coverage.h"

namespace lp {

class CeresRefine final : public Strategy {
 public:
  struct Options {
    bool refine_offsets = false;
    SoftSettings soft;  // downsample, blur, max_scale_change, max_offset, epsilon, tile
    // Ceres' own options, under "solver" (names as in ceres::Solver::Options).
    int max_num_iterations = 50;
    double function_tolerance = 1e-6, gradient_tolerance = 1e-10, parameter_tolerance = 1e-8;
    double initial_trust_region_radius = 1e4, max_trust_region_radius = 1e16, min_trust_region_radius = 1e-32;
    std::string linear_solver_type = "SPARSE_NORMAL_CHOLESKY";
    std::string trust_region_strategy_type = "LEVENBERG_MARQUARDT";
    int num_threads = 1;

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
