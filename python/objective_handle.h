#pragma once
// The Python module's objective and reference objects (python/objective.cpp), shared with the
// Python strategies (python/python_strategy.cpp), which evaluate through the same objective.
#include <memory>

#include "framework/image/image.h"
#include "framework/objective/objective.h"
#include "framework/objective/objective_registry.h"
#include "python/bindings.h"

namespace lp::python {

struct ObjectiveHandle {
  ObjectiveConfig config;
  Image guide;
  Shapes shapes;
  std::unique_ptr<Objective> objective;
  std::unique_ptr<ObjectiveScratch> scratch;  // for serial calls, which hold the GIL
};

struct ReferenceHandle {
  ReferenceHandle(std::shared_ptr<ObjectiveHandle> objective, Pattern pattern);
  double evaluate(const ChangeSet& change);
  double apply(const ChangeSet& change);

  std::shared_ptr<ObjectiveHandle> objective;
  Pattern pattern;
  std::unique_ptr<ReferenceState> state;  // null when the objective keeps none
  double z = 0.0;
};

}  // namespace lp::python
