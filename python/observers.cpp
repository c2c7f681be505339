#include <cmath>
#include <pybind11/numpy.h>

#include "python/run_bridge.h"

namespace lp::python {

namespace {

PyObject* method(py::handle target, const char* name) {
  if (!py::hasattr(target, name)) return nullptr;
  return py::getattr(target, name).release().ptr();
}

}  // namespace

py::dict summary_dict(const RunSummary& s) {
  py::dict d;
  d["reason"] = stop_reason_name(s.reason);
  d["iterations"] = s.iterations;
  d["evaluations"] = s.evaluations;
  d["accepted"] = s.accepted;
  d["z_initial"] = s.z_initial;
  d["z_final"] = s.z_final;
  d["wall_s"] = s.wall_s;
  d["instances"] = s.instances;
  return d;
}

PyObserver::PyObserver(py::handle target) {
  begin_ = method(target, "begin");
  end_ = method(target, "end");
  iteration_ = method(target, "on_iteration");
  if (!iteration_ && !begin_ && !end_) {
    if (!PyCallable_Check(target.ptr()))
      throw py::type_error("observers: expected callables or objects with begin/on_iteration/end, got " +
                           py::str(py::type::of(target)).cast<std::string>());
    iteration_ = py::reinterpret_borrow<py::object>(target).release().ptr();
  }
}

PyObserver::~PyObserver() {
  py::gil_scoped_acquire gil;
  Py_XDECREF(begin_);
  Py_XDECREF(iteration_);
  Py_XDECREF(end_);
}

void PyObserver::begin(const RunInfo& info, const Pattern& initial) {
  if (!begin_) return;
  py::gil_scoped_acquire gil;
  py::dict d;
  d["strategy"] = info.strategy;
  d["candidates"] = info.candidates;
  d["seed"] = info.seed;
  d["z_initial"] = info.z_initial;
  d["instances_initial"] = info.instances_initial;
  // z_lower_bound as before (a proven bound, else NaN); the reference z is read against, by label.
  d["z_lower_bound"] = info.reference.proven ? info.reference.value : std::nan("");
  d["quality_reference"] = info.reference.value;
  d["quality_reference_label"] = info.reference.label;
  d["pattern"] = initial;
  // Named: "py::handle(begin_)(d);" alone declares a variable begin_, and nothing was called.
  const py::handle call(begin_);
  call(d);
}

Action PyObserver::on_iteration(const IterationRecord& r, const Pattern& /*reference*/) {
  if (!iteration_) return Action::Continue;
  py::gil_scoped_acquire gil;
  py::dict d;
  d["iteration"] = r.iteration;
  d["evaluations"] = r.evaluations;
  d["z_min"] = r.z_min;
  d["z_max"] = r.z_max;
  d["z_reference"] = r.z_reference;
  d["wall_s"] = r.wall_s;
  d["accepted"] = r.accepted;
  d["instances"] = r.instances;
  d["stage"] = r.stage;
  d["z_candidates"] = py::array_t<double>(static_cast<py::ssize_t>(r.z_candidates.size()), r.z_candidates.data());
  const py::object stop = py::handle(iteration_)(d);
  return stop.is_none() || !PyObject_IsTrue(stop.ptr()) ? Action::Continue : Action::Stop;
}

void PyObserver::end(const RunSummary& summary, const Pattern& /*best*/) {
  if (!end_) return;
  py::gil_scoped_acquire gil;
  const py::handle call(end_);
  call(summary_dict(summary));
}

Action SignalWatch::on_iteration(const IterationRecord&, const Pattern&) {
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::milliseconds(100)) return Action::Continue;
  last_ = now;
  py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() == 0) return Action::Continue;
  raised.emplace();  // fetches the pending exception (KeyboardInterrupt)
  // As Ctrl-C stops the CLI's run: recorded as "interrupted", not as an observer's stop.
  interrupt->store(true);
  return Action::Continue;
}

}  // namespace lp::python
