#pragma once
// Shared by the Python module's sources (python/*.cpp, docs/python.md): the pieces each binds,
// and the checks every array and pattern from Python passes before C++ reads it, so that a bad
// value is a ValueError or TypeError, never undefined behaviour.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "framework/image/image.h"
#include "framework/objective/change_set.h"
#include "framework/pattern/pattern.h"
#include "framework/shape/shape.h"
#include "python/path_caster.h"

namespace lp::python {

namespace py = pybind11;

void bind_errors(py::module_& m);
void bind_pattern(py::module_& m);
void bind_inputs(py::module_& m);
void bind_render(py::module_& m);
void bind_objective(py::module_& m);
void bind_optimize(py::module_& m);

// The numpy dtype of one Instance, laid over its C++ layout (so a pattern's instances are viewed,
// not copied): x, y, scale (f8), rotation (3 f8, degrees), shape (i4), color (3 f4); its last 8
// bytes hold the id (Pattern.ids views them), unnamed so that rows of 6 fields still fit.
py::dtype instance_dtype();
// Instances from an array of instance_dtype, or of 10 numbers per row (x, y, scale, rx, ry, rz,
// shape, r, g, b; one row alone is one instance). TypeError/ValueError naming `what` otherwise.
// Also ValueError when there are more than a pattern file may hold (default_max_instances()).
std::vector<Instance> instances_from(const py::handle& array, const std::string& what);
void check_instance_count(std::size_t count, const std::string& what);

// Throws ValueError naming `what`[`index`] ("pattern.instances[3].scale = -2: must be > 0"; no
// index when < 0) unless every value can be rasterized: finite, scale > 0, shape an index of
// `shape_count` shapes, colour in [0, 1].
void check_instance(const Instance& inst, std::size_t shape_count, const std::string& what, std::int64_t index = -1);
void check_pattern(const Pattern& pattern, std::size_t shape_count, int width, int height, const std::string& what);
// A change of `reference`: indices in range and ascending, new instances valid.
void check_change(const ChangeSet& change, std::size_t reference_size, std::size_t shape_count,
                  const std::string& what);

// A dict or list from Python as JSON text for the project's readers. Python's json writes NaN and
// Infinity, which JSON has not (the reader said "malformed JSON"): a non-finite number is a
// ValueError naming its place, "objective: /sigma = nan: must be a finite number".
std::string json_text(const py::handle& obj, const std::string& source);

// Says each line through warnings.warn (UserWarning), then raises `interrupt`, the KeyboardInterrupt
// a call kept, or one pending now: a warning made an error (-W error) is raised only when there is
// no interrupt, which always wins. With the GIL.
void warn_in_python(const std::vector<std::string>& lines, std::optional<py::error_already_set>& interrupt);

// Shape specs from Python: a list or tuple of strings; TypeError naming `what` otherwise.
std::vector<std::string> spec_list(const py::handle& obj, const std::string& what);

// A guide array as lightplan.load_guide returns it (float, (height, width), V in [0, 1]).
Image guide_from_array(const py::handle& obj);

// Shapes loaded for Python: the ShapeSet and the specs it was loaded from.
struct Shapes {
  std::vector<std::string> specs;
  ShapeSet set;
};
// A Shapes, or a list of specs loaded now.
Shapes shapes_from(const py::handle& obj);

// Many one-instance changes kept as arrays (lightplan.ChangeBatch): candidate k is op[k] 0,
// replace instance index[k] by instances[k]; 1, remove instance index[k]; 2, add instances[k].
// Made from numpy arrays with one copy and no allocation per change.
struct ChangeBatch {
  std::vector<std::uint8_t> op;
  std::vector<std::int32_t> index;
  std::vector<Instance> instances;
  std::size_t size() const { return op.size(); }
  void get(std::size_t k, ChangeSet& out) const;  // `out` is cleared first (its capacity kept)
};

// A candidate list from Python: a ChangeBatch (read where it lives: `keep` holds it), or a list
// of Change or of Pattern objects (copied). Released with the GIL held.
struct Candidates {
  const ChangeBatch* batch = nullptr;
  py::object keep;
  std::vector<ChangeSet> changes;  // when given as changes
  std::vector<Pattern> patterns;   // when given as whole patterns
  bool whole = false;
  std::size_t size() const { return batch ? batch->size() : whole ? patterns.size() : changes.size(); }
  // Candidate k as a change (not for whole patterns).
  void get(std::size_t k, ChangeSet& out) const {
    if (batch) batch->get(k, out);
    else out = changes[k];
  }
};
// Checks every change against a reference of `reference_size` instances (check_change).
void check_candidates(const Candidates& c, std::size_t reference_size, std::size_t shape_count,
                      const std::string& what);
Candidates candidates_from(const py::handle& obj, const std::string& what);

}  // namespace lp::python
