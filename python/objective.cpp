// lightplan.objective(NAME, guide, shapes, **options): every registered objective
// (framework/objective/objective_registry.h), its full evaluation, and its reference state with
// change-set evaluation. Batches run in parallel in C++ with the GIL released; an objective that
// keeps no reference state scores changes by applying them and evaluating the whole pattern
// (equal values, objective.h).
#include <algorithm>
#include <chrono>
#include <memory>
#include <optional>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "framework/core/json_reader.h"
#include "framework/objective/objective_registry.h"
#include "python/bindings.h"
#include "python/objective_handle.h"

namespace lp::python {

using namespace pybind11::literals;

namespace {

std::shared_ptr<ObjectiveHandle> make_objective_py(const py::object& type, const py::object& guide,
                                                   const py::object& shapes, const py::kwargs& options) {
  py::dict block;
  if (py::isinstance<py::dict>(type)) block = py::dict(type);
  else block["type"] = type;
  // `animation` (a config's "animation" block) is the motion in_motion scores, not an option.
  py::object animation = py::none();
  for (auto item : options) {
    if (py::str(item.first).cast<std::string>() == "animation")
      animation = py::reinterpret_borrow<py::object>(item.second);
    else block[item.first] = item.second;
  }
  const std::string text = json_text(block, "objective");
  auto h = std::make_shared<ObjectiveHandle>();
  h->config = read_objective(parse_json_text(text, "objective"), "objective", "");
  if (!animation.is_none()) {
    if (!py::isinstance<py::dict>(animation))
      throw py::type_error("animation: must be a dict (a config's \"animation\" block), not " +
                           py::str(py::type::of(animation).attr("__name__")).cast<std::string>());
    h->config.animation = parse_json_text(json_text(animation, "animation"), "animation");
  }
  h->guide = guide_from_array(guide);
  h->shapes = shapes_from(shapes);
  h->objective = make_objective(h->config, h->guide, h->shapes.set);
  h->scratch = h->objective->make_scratch();
  return h;
}

// Ctrl-C between chunks of a long batch: the GIL is taken only to ask for pending signals, and
// chunks grow or shrink so that each takes 50 to 200 ms whatever a candidate costs.
void check_signals() {
  py::gil_scoped_acquire gil;
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();
}

// The values of `c`'s candidates against `reference` (and `state`, when the objective keeps one),
// in parallel, into `out`. Called without the GIL.
void evaluate_all(const Objective& objective, const Pattern* reference, const ReferenceState* state,
                  const Candidates& c, double* out, int threads) {
  tbb::enumerable_thread_specific<std::unique_ptr<ObjectiveScratch>> scratch([&] { return objective.make_scratch(); });
  tbb::enumerable_thread_specific<Pattern> built;
  tbb::enumerable_thread_specific<ChangeSet> change;
  std::size_t first = 0, last = 0;
  auto body = [&] {
    tbb::parallel_for(first, last, [&](std::size_t k) {
      ObjectiveScratch& s = *scratch.local();
      if (c.whole) {
        out[k] = objective.evaluate(c.patterns[k], s);
        return;
      }
      const ChangeSet* ch = &change.local();
      if (c.batch) c.batch->get(k, change.local());
      else ch = &c.changes[k];
      if (state && score_change_incrementally(*ch, reference->instances.size()))
        out[k] = objective.evaluate_change(*state, *reference, *ch, s);
      else {
        Pattern& p = built.local();
        apply_change(*reference, *ch, p);
        out[k] = objective.evaluate(p, s);
      }
    });
  };
  std::optional<tbb::task_arena> arena;
  if (threads > 0) arena.emplace(threads);
  for (std::size_t chunk = 16; first < c.size(); first = last) {
    last = std::min(c.size(), first + chunk);
    const auto t0 = std::chrono::steady_clock::now();
    if (arena) arena->execute(body);
    else body();
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (took < 0.05 && chunk < (std::size_t{1} << 20)) chunk *= 2;
    else if (took > 0.2 && chunk > 1) chunk /= 2;
    if (last < c.size()) check_signals();
  }
}

void check_threads(int threads) {
  if (threads < 0 || threads > 1024)
    throw py::value_error("threads = " + std::to_string(threads) + ": must be in [0, 1024] (0: every core)");
}

void check_all(const Candidates& c, const ObjectiveHandle& h, const Pattern* reference) {
  const Objective& o = *h.objective;
  if (c.whole) {
    for (std::size_t k = 0; k < c.size(); ++k)
      check_pattern(c.patterns[k], h.shapes.set.size(), o.width(), o.height(), "candidates[" + std::to_string(k) + "]");
    return;
  }
  if (!reference && c.size() > 0)
    throw py::type_error("Objective.evaluate_many takes patterns; score changes with Objective.reference(pattern)");
  if (reference) check_candidates(c, reference->instances.size(), h.shapes.set.size(), "candidates");
}

py::array_t<double> evaluate_many_py(const ObjectiveHandle& h, const Pattern* reference, const ReferenceState* state,
                                     const py::object& candidates, int threads) {
  check_threads(threads);
  const Candidates c = candidates_from(candidates, "candidates");
  check_all(c, h, reference);
  py::array_t<double> out(static_cast<py::ssize_t>(c.size()));
  double* dst = out.mutable_data();
  py::gil_scoped_release nogil;
  evaluate_all(*h.objective, reference, state, c, dst, threads);
  return out;
}

}  // namespace

Image guide_from_array(const py::handle& obj) {
  if (!py::isinstance<py::array>(obj)) throw py::type_error("guide: expected a numpy array (lightplan.load_guide)");
  const py::array arr = py::reinterpret_borrow<py::array>(obj);
  if (arr.ndim() != 2)
    throw py::value_error("guide: expected shape (height, width), got " + std::to_string(arr.ndim()) + " dimensions");
  if (arr.dtype().kind() != 'f')
    throw py::type_error("guide: expected a float array of V in [0, 1], got dtype " +
                         py::str(arr.dtype()).cast<std::string>());
  if (arr.shape(0) < 1 || arr.shape(1) < 1 || arr.shape(0) > 16384 || arr.shape(1) > 16384)
    throw py::value_error("guide: each side must be in [1, 16384]");
  auto v = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(arr);
  Image g(static_cast<int>(arr.shape(1)), static_cast<int>(arr.shape(0)), 1);
  std::copy(v.data(), v.data() + g.data.size(), g.data.begin());
  for (float x : g.data)
    if (!(x >= 0.0f && x <= 1.0f))
      throw py::value_error("guide: values must be in [0, 1] (lightplan.load_guide gives such)");
  return g;
}

ReferenceHandle::ReferenceHandle(std::shared_ptr<ObjectiveHandle> h, Pattern p)
    : objective(std::move(h)), pattern(std::move(p)) {
  check_pattern(pattern, objective->shapes.set.size(), objective->objective->width(), objective->objective->height(),
                "pattern");
  const Objective& o = *objective->objective;
  if (o.supports_changes()) {
    state = o.make_reference(pattern, *objective->scratch);
    z = state->z;
  } else {
    z = o.evaluate(pattern, *objective->scratch);
  }
}

double ReferenceHandle::evaluate(const ChangeSet& change) {
  const Objective& o = *objective->objective;
  check_change(change, pattern.instances.size(), objective->shapes.set.size(), "change");
  std::shared_lock lock(mutex, std::defer_lock);
  lock_without_gil(lock);
  if (state && score_change_incrementally(change, pattern.instances.size()))
    return o.evaluate_change(*state, pattern, change, *objective->scratch);
  Pattern p;
  apply_change(pattern, change, p);
  return o.evaluate(p, *objective->scratch);
}

double ReferenceHandle::apply(const ChangeSet& change) {
  const Objective& o = *objective->objective;
  check_change(change, pattern.instances.size(), objective->shapes.set.size(), "change");
  std::unique_lock lock(mutex, std::defer_lock);
  lock_without_gil(lock);
  if (state && score_change_incrementally(change, pattern.instances.size())) {
    o.apply_change(*state, pattern, change, *objective->scratch);
    apply_change(pattern, change);
    z = state->z;
  } else if (state) {
    apply_change(pattern, change);  // a large change: the state made afresh is cheaper
    state = o.make_reference(pattern, *objective->scratch);
    z = state->z;
  } else {
    apply_change(pattern, change);
    z = o.evaluate(pattern, *objective->scratch);
  }
  return z;
}

void bind_objective(py::module_& m) {
  py::class_<ObjectiveHandle, std::shared_ptr<ObjectiveHandle>>(m, "Objective",
                                                                "A registered objective for one guide and shape set.")
      .def_property_readonly("name", [](const ObjectiveHandle& h) { return h.objective->name(); })
      .def_property_readonly("width", [](const ObjectiveHandle& h) { return h.objective->width(); })
      .def_property_readonly("height", [](const ObjectiveHandle& h) { return h.objective->height(); })
      .def_property_readonly("shapes", [](const ObjectiveHandle& h) { return h.shapes; })
      .def_property_readonly(
          "lower_bound", [](const ObjectiveHandle& h) { return h.objective->lower_bound(); },
          "z_LB: the lowest value any binary render can reach (NaN: unknown)")
      .def_property_readonly(
          "quality_reference",
          [](const ObjectiveHandle& h) {
            const QualityReference r = h.objective->quality_reference();
            py::dict d;
            d["value"] = r.value;
            d["label"] = r.label;
            d["proven"] = r.proven;
            return d;
          },
          "what z is read against: {'value', 'label' ('z_LB': a proven bound; 'z_ht': density's best pixel "
          "halftone), 'proven'}; density's is computed on first use")
      .def_property_readonly(
          "supports_changes", [](const ObjectiveHandle& h) { return h.objective->supports_changes(); },
          "whether it scores change sets from the changed instances alone")
      .def(
          "evaluate",
          [](ObjectiveHandle& h, const Pattern& p) {
            check_pattern(p, h.shapes.set.size(), h.objective->width(), h.objective->height(), "pattern");
            return h.objective->evaluate(p, *h.scratch);
          },
          "pattern"_a, "z of the pattern (lower is better, in [0, 1]); no copy of the pattern is made")
      .def(
          "evaluate_many",
          [](const ObjectiveHandle& h, const py::object& patterns, int threads) {
            return evaluate_many_py(h, nullptr, nullptr, patterns, threads);
          },
          "patterns"_a, "threads"_a = 0,
          "z of each pattern of a list, in parallel in C++ without the GIL (threads 0: every core)")
      .def(
          "reference",
          [](std::shared_ptr<ObjectiveHandle> h, const Pattern& p) {
            return std::make_unique<ReferenceHandle>(std::move(h), p);
          },
          "pattern"_a, "the objective's record of a reference pattern (a copy of it), to score changes of it");

  py::class_<ReferenceHandle>(m, "Reference", "A reference pattern and the objective's state of it.")
      .def_readonly("z", &ReferenceHandle::z)
      .def_property_readonly(
          "pattern",
          [](const ReferenceHandle& r) {
            std::shared_lock lock(r.mutex, std::defer_lock);
            lock_without_gil(lock);
            return r.pattern;
          },
          "a copy of the reference pattern")
      .def("__len__", [](const ReferenceHandle& r) { return r.pattern.instances.size(); })
      .def("evaluate", &ReferenceHandle::evaluate, "change"_a,
           "z of the reference with `change` applied (the state is unchanged)")
      .def(
          "evaluate_many",
          [](const ReferenceHandle& r, const py::object& changes, int threads) {
            std::shared_lock lock(r.mutex, std::defer_lock);
            lock_without_gil(lock);
            return evaluate_many_py(*r.objective, &r.pattern, r.state.get(), changes, threads);
          },
          "changes"_a, "threads"_a = 0,
          "z of each change (a lightplan.ChangeBatch or a list of Change or Pattern), in parallel in C++ without the "
          "GIL")
      .def("apply", &ReferenceHandle::apply, "change"_a, "moves the reference to the changed pattern; returns its z");

  m.def(
      "objective", &make_objective_py, "type"_a, "guide"_a, "shapes"_a,
      "An objective by its registered type (lightplan.objective_names()) or its whole config block as a dict, with its "
      "options as keywords: objective(\"density\", guide, shapes, sigma=1.5). guide: a float array (height, width) of "
      "V "
      "in [0, 1]; shapes: a lightplan.Shapes or a list of specs. For \"in_motion\", animation=dict is the config's "
      "\"animation\" block the pattern moves by (default: the default motion).");
}

}  // namespace lp::python
