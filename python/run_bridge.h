#pragma once
// Python inside a C++ run (python/optimize.cpp): observers and strategies written in Python,
// called from the run's thread with the GIL taken for each call. The run itself holds no GIL,
// so its candidates are evaluated on TBB's threads while Python waits.
#include <atomic>
#include <chrono>
#include <memory>
#include <optional>
#include <string>

#include "framework/optimize/observer.h"
#include "python/bindings.h"
#include "strategies/pipeline/pipeline.h"

namespace lp::python {

// A Python observer: a callable taking each iteration's record (a dict), or an object with any of
// begin(info), on_iteration(record) and end(summary). A true return from on_iteration stops the
// run; an exception ends it (the run file is closed, marked failed) and reaches the caller.
class PyObserver final : public Observer {
 public:
  explicit PyObserver(py::handle target);  // with the GIL
  ~PyObserver() override;
  void begin(const RunInfo& info, const Pattern& initial) override;
  Action on_iteration(const IterationRecord& record, const Pattern& reference) override;
  void end(const RunSummary& summary, const Pattern& best) override;

 private:
  PyObject* begin_ = nullptr;  // owned references (released with the GIL), null when absent
  PyObject* iteration_ = nullptr;
  PyObject* end_ = nullptr;
};

// Ctrl-C in Python: every 0.1 s the run asks the interpreter for pending signals (with the GIL);
// a KeyboardInterrupt stops the run cleanly and is raised again once the run file is closed.
class SignalWatch final : public Observer {
 public:
  explicit SignalWatch(std::atomic<bool>* run_interrupt) : interrupt(run_interrupt) {}
  Action on_iteration(const IterationRecord& record, const Pattern& reference) override;
  std::optional<py::error_already_set> raised;  // touched with the GIL only
  std::atomic<bool>* interrupt;                 // the run's Budget::interrupt

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

py::dict summary_dict(const RunSummary& s);

// A pipeline of one stage running the Python strategy `target` (a borrowed reference the caller
// keeps alive for the run) in the shared stochastic loop (framework/optimize/stochastic_loop.h).
// Made with the GIL.
std::unique_ptr<Pipeline> make_python_pipeline(py::handle target);

}  // namespace lp::python
