#include "framework/objective/objective.h"

#include <stdexcept>

namespace lp {

// The interface's defaults, for objectives without these capabilities: callers check
// supports_changes() / exact_sums() / has_residual() first, so reaching one is a programming error.
std::unique_ptr<ReferenceState> Objective::make_reference(const Pattern&, ObjectiveScratch&) const {
  throw std::logic_error(name() + ": no incremental evaluation");
}
double Objective::evaluate_change(const ReferenceState&, const Pattern&, const ChangeSet&, ObjectiveScratch&,
                                  Footprint*) const {
  throw std::logic_error(name() + ": no incremental evaluation");
}
void Objective::apply_change(ReferenceState&, const Pattern&, const ChangeSet&, ObjectiveScratch&) const {
  throw std::logic_error(name() + ": no incremental evaluation");
}
std::int64_t Objective::evaluate_sum(const Pattern&, ObjectiveScratch&) const {
  throw std::logic_error(name() + ": no exact sums");
}
std::int64_t Objective::reference_sum(const ReferenceState&) const {
  throw std::logic_error(name() + ": no exact sums");
}
std::int64_t Objective::evaluate_change_sum(const ReferenceState&, const Pattern&, const ChangeSet&, ObjectiveScratch&,
                                            Footprint*) const {
  throw std::logic_error(name() + ": no exact sums");
}
void Objective::cell_indices(const Pattern&, int, double, ObjectiveScratch&, CellIndices&) const {
  throw std::logic_error(name() + ": no difference image");
}

}  // namespace lp
