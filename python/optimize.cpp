// lightplan.optimize: one run of `lightplan optimize` (app/jobs/optimize_job.h, the CLI's and the
// studio's own code path, so the run files are the same) with any registered strategy or one written in Python
// (python_strategy.cpp), and Python observers. The run holds no GIL; Python is called back with it.
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <optional>

#include <tbb/global_control.h>

#include "app/jobs/optimize_job.h"
#include "framework/core/error.h"
#include "framework/core/json_reader.h"
#include "python/run_bridge.h"

namespace lp::python {

namespace fs = std::filesystem;
using namespace pybind11::literals;

namespace {

Json config_from(const py::object& config, std::string& source, fs::path& base_dir) {
  if (config.is_none()) {
    source = "config";
    return Json::object();
  }
  if (py::isinstance<py::dict>(config)) {
    source = "config";
    return parse_json_text(json_text(config, source), source);
  }
  if (py::isinstance<py::str>(config) || py::hasattr(config, "__fspath__")) {
    const fs::path path = config.cast<fs::path>();
    source = path.string();
    base_dir = fs::absolute(path).parent_path();
    return parse_json_file(path);
  }
  throw py::type_error("optimize: config must be a dict, a path to a JSON file, or None");
}

// The result namespace: the files written, each layer's summary, the pattern (or one per layer).
py::object result_namespace(const jobs::PreparedOptimize& job, const jobs::OptimizeResult& result) {
  py::dict r;
  py::list files, summaries;
  if (!job.out.empty()) {
    files.append(job.out.string());
    for (const auto& l : job.layers) files.append(l.pattern_out.string());
    files.append(job.render_out.string());
  }
  for (const auto& s : result.summaries) summaries.append(summary_dict(s));
  r["files"] = files;
  r["summaries"] = summaries;
  const std::size_t ran = result.summaries.size();  // later layers are skipped after a stop
  if (!job.layered) {
    r["pattern"] = job.layers[0].pattern;
    for (auto item : summary_dict(result.summaries[0])) r[item.first] = item.second;
  } else {
    py::dict patterns;
    for (std::size_t k = 0; k < ran; ++k) patterns[py::str(job.layers[k].name)] = job.layers[k].pattern;
    r["patterns"] = patterns;
  }
  r["interrupted"] = result.interrupted;
  return py::module_::import("types").attr("SimpleNamespace")(**r);
}

// Warnings said without the GIL, warned with it once the run has ended (warn_in_python).
struct SaidWarnings {
  std::vector<std::string> lines;
  std::mutex mutex;
  WarnFn sink() {
    return [this](const std::string& m) {
      std::lock_guard lock(mutex);
      lines.push_back(m);
    };
  }
};

py::object optimize_py(const py::object& config, const py::object& guide,
                       const std::optional<std::vector<std::string>>& shapes, const std::optional<fs::path>& run_file,
                       const py::object& strategy, const py::object& observers, const std::optional<long long>& seed,
                       const std::optional<long long>& threads, bool force, bool quiet) {
  jobs::OptimizeRequest rq;
  rq.base_dir = fs::current_path();
  rq.doc = config_from(config, rq.source, rq.base_dir);
  if (!rq.doc.is_object()) fail_input(rq.source, "the document must be a JSON object");
  Image guide_pixels;
  if (py::isinstance<py::array>(guide)) {
    guide_pixels = guide_from_array(guide);
    rq.guide_image = &guide_pixels;
  } else if (!guide.is_none()) {
    jobs::set_config_guide(rq.doc, guide.cast<fs::path>().string());
  }
  if (shapes) jobs::set_config_shapes(rq.doc, *shapes);
  if (seed) rq.doc["seed"] = *seed;
  if (threads) rq.doc["threads"] = *threads;
  if (run_file) rq.out = fs::absolute(*run_file);
  rq.force = force;
  SaidWarnings said;
  rq.warn = said.sink();
  if (!strategy.is_none()) {
    if (rq.doc.contains("strategy"))
      fail_input(rq.source,
                 "/strategy: the config names a strategy and optimize() was given strategy=; give one of them");
    rq.strategy = [target = strategy.ptr()](const RunConfig&) {
      py::gil_scoped_acquire gil;
      return make_python_pipeline(target);
    };
  }
  std::vector<std::unique_ptr<PyObserver>> watchers;
  py::list given;
  if (observers.is_none()) given = py::list();
  else if (py::isinstance<py::list>(observers) || py::isinstance<py::tuple>(observers)) given = py::list(observers);
  else given.append(observers);
  for (py::handle o : given) watchers.push_back(std::make_unique<PyObserver>(o));
  std::atomic<bool> interrupt{false};
  SignalWatch signals(&interrupt);
  jobs::OptimizeHooks hooks;
  hooks.interrupt = &interrupt;
  hooks.quiet = quiet;
  hooks.progress = stderr;  // the interpreter's, as the CLI's
  hooks.add_observers = [&](std::size_t, Observers& observers) {
    for (auto& w : watchers) observers.push_back(w.get());
    observers.push_back(&signals);
  };
  std::optional<jobs::PreparedOptimize> job;
  std::optional<jobs::OptimizeResult> result;
  {
    py::gil_scoped_release nogil;
    job.emplace(jobs::prepare_optimize(std::move(rq)));
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(job->threads));
    result.emplace(jobs::run_optimize(*job, hooks));
    // The observers' Python references go with the GIL, which the destructors take.
    watchers.clear();
  }
  warn_in_python(said.lines, signals.raised);  // raises the run's KeyboardInterrupt, if it had one
  return result_namespace(*job, *result);
}

}  // namespace

void bind_optimize(py::module_& m) {
  m.def("optimize", &optimize_py, "config"_a = py::none(), "guide"_a = py::none(), "shapes"_a = py::none(),
        "run_file"_a = py::none(), "strategy"_a = py::none(), "observers"_a = py::none(), "seed"_a = py::none(),
        "threads"_a = py::none(), "force"_a = false, "quiet"_a = true,
        "Runs `lightplan optimize`: config is a dict or a JSON file (the CLI's format; None: the defaults); guide (a "
        "path, or an array as load_guide returns, fitted to the render size) and shapes override its guide and shape "
        "specs, seed and threads its keys. run_file: the HDF5 run file to "
        "write (with RUN.pattern.json and RUN.png beside it, as the CLI), or None for none. strategy: a Python "
        "strategy object (docs/python.md) instead of the config's strategy. observers: callables taking each "
        "iteration's record (a dict; return True to stop) or objects with begin/on_iteration/end. Returns a namespace: "
        "pattern, reason, iterations, evaluations, accepted, z_initial, z_final, wall_s, instances, summaries, files.");
}

}  // namespace lp::python
