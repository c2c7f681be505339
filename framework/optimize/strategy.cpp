#include "framework/optimize/strategy.h"

#include "framework/core/error.h"

namespace lp {

void check_objective(const Strategy& strategy, const Objective& objective, const std::string& source) {
  if (strategy.needs_residual() && !objective.has_residual())
    fail_input(source, "/objective/type = \"" + objective.name() + "\": strategy " + strategy.name() +
                           " reads the difference image R, which this objective does not have");
}

}  // namespace lp
