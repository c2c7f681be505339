#pragma once
// The Python module's objective and reference objects (python/objective.cpp), shared with the
// Python strategies (python/python_strategy.cpp), which evaluate through the same objective.
#include <memory>
#include <shared_mutex>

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
  // evaluate_many reads the state without the GIL, so another Python thread's apply() waits.
  // Taken without the GIL (which the holder may need before it lets go), then the GIL again.
  mutable std::shared_mutex mutex;
};

// Locks `lock` with the GIL let go meanwhile; returns with the GIL held again.
template <class Lock>
void lock_without_gil(Lock& lock) {
  py::gil_scoped_release nogil;
  lock.lock();
}

}  // namespace lp::python
