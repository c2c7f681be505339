// A strategy written in Python, run by the shared stochastic loop: the Python object proposes a
// whole iteration's K candidates in one call (serially, with the GIL), the loop evaluates them in
// parallel in C++ without it, picks the best and accepts it (the object's accept(), or the
// paper's rule: strictly better). The interface, documented in docs/python.md:
//
//   name = "my_search"      recorded in the run file as the strategy (default: the class name)
//   candidates = 256        K, candidates per iteration
//   options = {...}         optional, recorded as the stage's options
//   begin(info)             optional; info: seed, width, height, shapes, candidates, lower_bound,
//   quality_reference(_label);
//                           may return the starting Pattern (default: the run's, empty)
//   prepare(reference, z)   optional; for the starting reference and after every accept
//   propose(reference, iteration, count) -> a ChangeBatch, or a list of Change or of Pattern
//   accept(z_best, z_reference, iteration) -> bool   optional
//
// Determinism: the loop asks propose() once per iteration in order, so a proposer that draws its
// numbers from (seed, iteration) gives the same run at any thread count.
#include <memory>

#include "framework/optimize/stochastic_loop.h"
#include "python/run_bridge.h"

namespace lp::python {

namespace {

class PyProposer final : public Proposer {
 public:
  PyProposer(py::handle target, std::size_t shape_count) : target_(target), shape_count_(shape_count) {
    has_prepare_ = py::hasattr(target, "prepare");
    has_accept_ = py::hasattr(target, "accept");
  }
  ~PyProposer() override {
    py::gil_scoped_acquire gil;
    reference_ = py::object();
    candidates_ = Candidates{};
  }

  void prepare(const Pattern& reference, double z, const ReferenceState*) override {
    py::gil_scoped_acquire gil;
    reference_ = py::cast(reference);  // one copy per new reference, shared by its propose() calls
    if (has_prepare_) target_.attr("prepare")(reference_, z);
  }

  void begin_iteration(const Pattern& reference, std::int64_t iteration, int K) override {
    py::gil_scoped_acquire gil;
    const py::object result = target_.attr("propose")(reference_, iteration, K);
    Candidates c = candidates_from(result, "propose()");
    candidates_ = Candidates{};
    if (c.size() != static_cast<std::size_t>(K))
      throw py::value_error("propose() returned " + std::to_string(c.size()) + " candidates at iteration " +
                            std::to_string(iteration) + "; expected candidates = " + std::to_string(K));
    const std::size_t n = reference.instances.size();
    if (c.whole) {
      // A whole pattern is the change that replaces every instance: the loop evaluates it whole.
      c.changes.resize(c.patterns.size());
      for (std::size_t k = 0; k < c.patterns.size(); ++k) {
        check_pattern(c.patterns[k], shape_count_, reference.width, reference.height,
                      "propose()[" + std::to_string(k) + "]");
        for (std::size_t i = 0; i < n; ++i) c.changes[k].removed.push_back(static_cast<std::int32_t>(i));
        c.changes[k].added = std::move(c.patterns[k].instances);
      }
      c.patterns.clear();
      c.whole = false;
    }
    check_candidates(c, n, shape_count_, "propose()");
    candidates_ = std::move(c);
  }

  // Reads the batch (or list) where it lives: concurrent calls only read it.
  void propose(const Pattern&, std::int64_t, int k, ChangeSet& out) const override {
    candidates_.get(static_cast<std::size_t>(k), out);
  }

  bool accept(double z_best, double z_reference, std::int64_t iteration) override {
    if (!has_accept_) return z_best < z_reference;
    py::gil_scoped_acquire gil;
    const py::object answer = target_.attr("accept")(z_best, z_reference, iteration);
    // A bool or numpy's; anything else is a mistake, not a truth value.
    const std::string type = py::str(py::type::of(answer).attr("__name__")).cast<std::string>();
    if (!py::isinstance<py::bool_>(answer) && type != "bool_")
      throw py::type_error("strategy: accept() returned " + type + " " +
                           py::repr(answer).cast<std::string>().substr(0, 40) + "; expected a bool");
    return PyObject_IsTrue(answer.ptr()) == 1;
  }

 private:
  py::handle target_;  // borrowed: the caller of optimize() keeps it alive
  std::size_t shape_count_;
  bool has_prepare_ = false, has_accept_ = false;
  py::object reference_;
  Candidates candidates_;
};

class PyStrategy final : public Strategy {
 public:
  explicit PyStrategy(py::handle target) : target_(target) {
    name_ = py::hasattr(target, "name") ? py::str(target.attr("name")).cast<std::string>()
                                        : py::str(py::type::of(target).attr("__name__")).cast<std::string>();
    if (!py::hasattr(target, "propose"))
      throw py::type_error("strategy " + name_ + ": has no propose(reference, iteration, count)");
    const py::object given = py::hasattr(target, "candidates") ? py::object(target.attr("candidates")) : py::int_(16);
    if (!py::isinstance<py::int_>(given) || py::isinstance<py::bool_>(given))
      throw py::type_error("strategy " + name_ + ": candidates = " + py::repr(given).cast<std::string>().substr(0, 40) +
                           ": must be an integer in [1, 65536]");
    if (given < py::int_(1) || given > py::int_(65536))
      throw py::value_error("strategy " + name_ + ": candidates = " + py::repr(given).cast<std::string>() +
                            ": must be in [1, 65536]");
    const long long k = given.cast<long long>();
    candidates_ = static_cast<int>(k);
  }
  std::string name() const override { return name_; }
  int candidates() const override { return candidates_; }

  RunSummary run(const Problem& problem, Pattern& inout, const Budget& budget, const Observers& observers) override {
    std::optional<PyProposer> proposer;
    {
      py::gil_scoped_acquire gil;
      if (py::hasattr(target_, "begin")) {
        py::dict info;
        info["seed"] = problem.seed;
        info["width"] = inout.width;
        info["height"] = inout.height;
        info["shapes"] = inout.shapes;
        info["candidates"] = candidates_;
        info["lower_bound"] = problem.objective.lower_bound();
        const QualityReference ref = problem.objective.quality_reference();
        info["quality_reference"] = ref.value;
        info["quality_reference_label"] = ref.label;
        const py::object start = target_.attr("begin")(info);
        if (!start.is_none()) {
          if (!py::isinstance<Pattern>(start))
            throw py::type_error("strategy " + name_ + ": begin() must return a Pattern or None");
          const Pattern& p = start.cast<const Pattern&>();
          check_pattern(p, problem.shapes.size(), inout.width, inout.height, "begin()");
          inout.instances = p.instances;
        }
      }
      proposer.emplace(target_, problem.shapes.size());
    }
    LoopSettings settings{name_, candidates_, problem.seed};
    return run_stochastic_loop(problem.objective, *proposer, settings, inout, budget, observers);
  }

 private:
  py::handle target_;
  std::string name_;
  int candidates_ = 16;
};

}  // namespace

std::unique_ptr<Pipeline> make_python_pipeline(py::handle target) {
  std::vector<Pipeline::Stage> stages(1);
  stages[0].strategy = std::make_unique<PyStrategy>(target);
  stages[0].options_json = py::hasattr(target, "options")
                               ? py::module_::import("json").attr("dumps")(target.attr("options")).cast<std::string>()
                               : "{}";
  return std::make_unique<Pipeline>(std::move(stages));
}

}  // namespace lp::python
