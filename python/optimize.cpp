// lightplan.optimize: one run of `lightplan optimize` (app/run/optimize_run.h, the CLI's own code
// path, so the run files are the same) with any registered strategy or one written in Python
// (python_strategy.cpp), and Python observers. The run holds no GIL; Python is called back with it.
#include <filesystem>
#include <optional>

#include "app/run/optimize_run.h"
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
    const std::string text = py::module_::import("json").attr("dumps")(config).cast<std::string>();
    return parse_json_text(text, source);
  }
  if (py::isinstance<py::str>(config) || py::hasattr(config, "__fspath__")) {
    const fs::path path = config.cast<fs::path>();
    source = path.string();
    base_dir = fs::absolute(path).parent_path();
    return parse_json_file(path);
  }
  throw py::type_error("optimize: config must be a dict, a path to a JSON file, or None");
}

py::object optimize_py(const py::object& config, const py::object& guide,
                       const std::optional<std::vector<std::string>>& shapes, const std::optional<fs::path>& run_file,
                       const py::object& strategy, const py::object& observers, const std::optional<long long>& seed,
                       const std::optional<long long>& threads, bool force, bool quiet) {
  OptimizeRequest rq;
  rq.base_dir = fs::current_path();
  rq.doc = config_from(config, rq.source, rq.base_dir);
  if (!rq.doc.is_object()) fail_input(rq.source, "the document must be a JSON object");
  Image guide_pixels;
  if (py::isinstance<py::array>(guide)) {
    guide_pixels = guide_from_array(guide);
    rq.guide_image = &guide_pixels;
  } else if (!guide.is_none()) {
    set_config_guide(rq.doc, guide.cast<fs::path>().string());
  }
  if (shapes) set_config_shapes(rq.doc, *shapes);
  if (seed) rq.doc["seed"] = *seed;
  if (threads) rq.doc["threads"] = *threads;
  if (run_file) rq.out = fs::absolute(*run_file);
  rq.force = force;
  rq.quiet = quiet;
  if (!strategy.is_none()) {
    if (rq.doc.contains("strategy"))
      fail_input(rq.source, "/strategy: the config names a strategy and optimize() was given strategy=; give one of them");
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
  SignalWatch signals;
  for (auto& w : watchers) rq.observers.push_back(w.get());
  rq.observers.push_back(&signals);
  std::optional<OptimizeResult> result;
  {
    py::gil_scoped_release nogil;
    result.emplace(run_optimize(rq));
    // The observers' Python references go with the GIL, which the destructors take.
    watchers.clear();
  }
  if (signals.raised) throw std::move(*signals.raised);

  py::dict r;
  py::list files, summaries;
  for (const auto& f : result->written) files.append(f.string());
  for (const auto& s : result->summaries) summaries.append(summary_dict(s));
  r["files"] = files;
  r["summaries"] = summaries;
  if (result->layers.size() == 1 && result->layers[0].empty()) {
    r["pattern"] = result->patterns[0];
    for (auto item : summary_dict(result->summaries[0])) r[item.first] = item.second;
  } else {
    py::dict patterns;
    for (std::size_t k = 0; k < result->patterns.size(); ++k) patterns[py::str(result->layers[k])] = result->patterns[k];
    r["patterns"] = patterns;
  }
  r["interrupted"] = result->interrupted;
  return py::module_::import("types").attr("SimpleNamespace")(**r);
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
