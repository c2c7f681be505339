// lightplan.Pattern (the public pattern format, docs/pattern-format.md, with a numpy view of its
// instances), lightplan.Change (a change set of a reference, framework/objective/change_set.h) and
// lightplan.ChangeBatch (many one-instance changes made from arrays in one call).
#include <filesystem>

#include "framework/core/error.h"
#include "framework/core/json_reader.h"
#include "framework/pattern/pattern_io.h"
#include "python/bindings.h"

namespace lp::python {

namespace fs = std::filesystem;
using namespace pybind11::literals;

namespace {

fs::path base_or_cwd(const std::optional<fs::path>& base) { return base ? fs::absolute(*base) : fs::current_path(); }

py::array instances_view(Pattern& p, py::handle owner) {
  return py::array(instance_dtype(), {static_cast<py::ssize_t>(p.instances.size())},
                   {static_cast<py::ssize_t>(sizeof(Instance))},
                   p.instances.empty() ? nullptr : static_cast<void*>(p.instances.data()), owner);
}

py::array instances_copy(const std::vector<Instance>& v) {
  py::array out(instance_dtype(), py::array::ShapeContainer{static_cast<py::ssize_t>(v.size())});
  if (!v.empty()) std::memcpy(out.mutable_data(), v.data(), v.size() * sizeof(Instance));
  return out;
}

// Views handed out earlier keep pointing at the old buffer: it lives on, in the pattern's
// __dict__, until the pattern goes, so no view ever reads freed memory.
void replace_instances(Pattern& p, py::object self, std::vector<Instance> fresh) {
  if (fresh.size() == p.instances.size()) {
    std::copy(fresh.begin(), fresh.end(), p.instances.begin());
    return;
  }
  auto* old = new std::vector<Instance>(std::move(p.instances));
  py::capsule keep(old, [](void* v) { delete static_cast<std::vector<Instance>*>(v); });
  py::dict d = self.attr("__dict__");
  if (!d.contains("_retired")) d["_retired"] = py::list();
  d["_retired"].cast<py::list>().append(keep);
  p.instances = std::move(fresh);
}

Json json_from_python(const py::handle& obj, const std::string& source) {
  if (py::isinstance<py::str>(obj)) return parse_json_text(obj.cast<std::string>(), source);
  return parse_json_text(json_text(obj, source), source);
}

Pattern make_pattern(int width, int height, const py::object& shape_specs, const py::object& instances) {
  const std::vector<std::string> shapes = spec_list(shape_specs, "shapes");
  if (width < 1 || height < 1 || width > 16384 || height > 16384)
    throw py::value_error("Pattern: size " + std::to_string(width) + "x" + std::to_string(height) +
                          ": must be in [1, 16384]");
  if (shapes.empty()) throw py::value_error("Pattern: shapes must name at least one shape");
  Pattern p;
  p.width = width, p.height = height;
  for (std::size_t i = 0; i < shapes.size(); ++i)
    p.shapes.push_back(resolve_shape_spec(shapes[i], fs::current_path(), "shapes[" + std::to_string(i) + "]"));
  p.instances = instances_from(instances, "instances");
  check_pattern(p, p.shapes.size(), 0, 0, "pattern");
  return p;
}

ChangeSet make_change(const py::object& replace_index, const py::object& replace, const py::object& removed,
                      const py::object& added) {
  ChangeSet c;
  const auto index =
      replace_index.is_none() ? std::vector<std::int64_t>{} : replace_index.cast<std::vector<std::int64_t>>();
  const auto values = instances_from(replace, "Change.replace");
  if (index.size() != values.size())
    throw py::value_error("Change: replace_index has " + std::to_string(index.size()) + " entries, replace " +
                          std::to_string(values.size()) + " instances");
  for (std::size_t k = 0; k < index.size(); ++k) {
    if (index[k] < 0 || index[k] > INT32_MAX)
      throw py::value_error("Change.replace_index: " + std::to_string(index[k]) + " is not an index");
    c.replaced.emplace_back(static_cast<std::int32_t>(index[k]), values[k]);
  }
  for (std::int64_t i : removed.is_none() ? std::vector<std::int64_t>{} : removed.cast<std::vector<std::int64_t>>()) {
    if (i < 0 || i > INT32_MAX) throw py::value_error("Change.removed: " + std::to_string(i) + " is not an index");
    c.removed.push_back(static_cast<std::int32_t>(i));
  }
  c.added = instances_from(added, "Change.added");
  return c;
}

// op 0: replace instance index[k] with instances[k]; 1: remove instance index[k]; 2: add instances[k].
ChangeBatch make_batch(const py::object& index_obj, const py::object& instances, const py::object& op_obj) {
  const py::array given = py::module_::import("numpy").attr("asarray")(index_obj);
  const char kind = given.dtype().kind();
  if ((kind != 'i' && kind != 'u') && given.size() > 0)
    throw py::type_error("ChangeBatch: index must hold integers, got dtype " +
                         py::str(given.dtype()).cast<std::string>());
  auto index = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(given);
  if (!index || index.ndim() != 1) throw py::value_error("ChangeBatch: index must be a 1-D array of integers");
  std::vector<Instance> values = instances_from(instances, "ChangeBatch.instances");
  const std::size_t n = static_cast<std::size_t>(index.shape(0));
  if (values.size() != n)
    throw py::value_error("ChangeBatch: " + std::to_string(n) + " indices but " + std::to_string(values.size()) +
                          " instances");
  py::array_t<std::int64_t, py::array::c_style | py::array::forcecast> op;
  if (!op_obj.is_none()) {
    const py::array op_given = py::module_::import("numpy").attr("asarray")(op_obj);
    if (op_given.dtype().kind() != 'i' && op_given.dtype().kind() != 'u' && op_given.size() > 0)
      throw py::type_error("ChangeBatch: op must hold integers, got dtype " +
                           py::str(op_given.dtype()).cast<std::string>());
    op = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>::ensure(op_obj);
    if (!op || op.ndim() != 1 || static_cast<std::size_t>(op.shape(0)) != n)
      throw py::value_error("ChangeBatch: op must be a 1-D array of integers as long as index");
  }
  ChangeBatch b;
  b.op.resize(n);
  b.index.resize(n);
  b.instances = std::move(values);
  auto ix = index.unchecked<1>();
  for (std::size_t k = 0; k < n; ++k) {
    const std::int64_t o = op_obj.is_none() ? 0 : op.at(static_cast<py::ssize_t>(k));
    const std::int64_t i = ix(static_cast<py::ssize_t>(k));
    if (o < 0 || o > 2)
      throw py::value_error("ChangeBatch: op[" + std::to_string(k) + "] = " + std::to_string(o) +
                            ": must be 0 (replace), 1 (remove) or 2 (add)");
    if (o != 2 && (i < 0 || i > INT32_MAX))
      throw py::value_error("ChangeBatch: index[" + std::to_string(k) + "] = " + std::to_string(i) +
                            " is not an index");
    b.op[k] = static_cast<std::uint8_t>(o);
    b.index[k] = o == 2 ? 0 : static_cast<std::int32_t>(i);
  }
  return b;
}

}  // namespace

void ChangeBatch::get(std::size_t k, ChangeSet& out) const {
  out.clear();
  if (op[k] == 0) out.replaced.emplace_back(index[k], instances[k]);
  else if (op[k] == 1) out.removed.push_back(index[k]);
  else out.added.push_back(instances[k]);
}

void check_candidates(const Candidates& c, std::size_t reference_size, std::size_t shape_count,
                      const std::string& what) {
  if (c.batch) {
    const ChangeBatch& b = *c.batch;
    for (std::size_t k = 0; k < b.size(); ++k) {
      if (b.op[k] != 2 && static_cast<std::size_t>(b.index[k]) >= reference_size)
        throw py::value_error(what + "[" + std::to_string(k) + "]: index " + std::to_string(b.index[k]) +
                              " is outside the reference's " + std::to_string(reference_size) + " instances");
      if (b.op[k] != 1) check_instance(b.instances[k], shape_count, what, static_cast<std::int64_t>(k));
    }
    return;
  }
  for (std::size_t k = 0; k < c.changes.size(); ++k)
    check_change(c.changes[k], reference_size, shape_count, what + "[" + std::to_string(k) + "]");
}

Candidates candidates_from(const py::handle& obj, const std::string& what) {
  Candidates c;
  if (py::isinstance<ChangeBatch>(obj)) {
    c.keep = py::reinterpret_borrow<py::object>(obj);
    c.batch = &c.keep.cast<const ChangeBatch&>();
    return c;
  }
  if (!py::isinstance<py::sequence>(obj) || py::isinstance<py::str>(obj))
    throw py::type_error(what +
                         ": expected a lightplan.ChangeBatch or a list of lightplan.Change or lightplan.Pattern");
  const py::sequence seq = py::reinterpret_borrow<py::sequence>(obj);
  const std::size_t n = seq.size();
  if (n > 0) c.whole = py::isinstance<Pattern>(seq[0]);
  for (std::size_t k = 0; k < n; ++k) {
    const py::object item = seq[k];
    if (c.whole && py::isinstance<Pattern>(item)) c.patterns.push_back(item.cast<const Pattern&>());
    else if (!c.whole && py::isinstance<ChangeSet>(item)) c.changes.push_back(item.cast<const ChangeSet&>());
    else
      throw py::type_error(what + "[" + std::to_string(k) + "]: expected a lightplan." +
                           (c.whole ? "Pattern" : "Change") + " like the first item, got " +
                           py::str(py::type::of(item)).cast<std::string>());
  }
  return c;
}

namespace {

// Pattern.instances = array: arrays carry no ids, so row i keeps the pattern's id i and rows
// past them get fresh ones; checked whole before the pattern changes.
void set_pattern_instances(py::object self, const py::object& v) {
  Pattern& p = self.cast<Pattern&>();
  std::vector<Instance> fresh = instances_from(v, "instances");
  if (p.has_ids) {
    std::uint64_t next = next_instance_id(p);
    for (std::size_t i = 0; i < fresh.size(); ++i) fresh[i].id = i < p.instances.size() ? p.instances[i].id : next++;
  }
  Pattern probe{p.width, p.height, {}, fresh, p.has_ids, {}};
  check_pattern(probe, p.shapes.size(), 0, 0, "pattern");
  replace_instances(p, self, std::move(fresh));
}

py::array pattern_ids_view(py::object self) {
  Pattern& p = self.cast<Pattern&>();
  return py::array(py::dtype("<u8"), {static_cast<py::ssize_t>(p.instances.size())},
                   {static_cast<py::ssize_t>(sizeof(Instance))},
                   p.instances.empty() ? nullptr : static_cast<void*>(&p.instances.front().id), self);
}

py::object pattern_groups(const Pattern& p) {
  if (p.groups.empty()) return py::none();
  py::array_t<double> centres({static_cast<py::ssize_t>(p.groups.centres.size()), py::ssize_t{2}});
  auto c = centres.mutable_unchecked<2>();
  for (std::size_t k = 0; k < p.groups.centres.size(); ++k)
    c(static_cast<py::ssize_t>(k), 0) = p.groups.centres[k][0],
                                   c(static_cast<py::ssize_t>(k), 1) = p.groups.centres[k][1];
  return py::dict("fuzzifier"_a = p.groups.fuzzifier, "centres"_a = centres);
}

void bind_pattern_class(py::module_& m) {
  py::class_<Pattern>(m, "Pattern", py::dynamic_attr(),
                      "A shape pattern: width x height pixels, the shape specs, and the instances (a numpy view).")
      .def(py::init(&make_pattern), "width"_a, "height"_a,
           "shapes"_a = py::make_tuple("builtin:triangle", "builtin:square", "builtin:circle"),
           "instances"_a = py::none())
      .def_readonly("width", &Pattern::width)
      .def_readonly("height", &Pattern::height)
      .def_readonly("shapes", &Pattern::shapes, "shape specs as resolved: builtin:NAME or absolute paths")
      .def_property(
          "instances", [](py::object self) { return instances_view(self.cast<Pattern&>(), self); },
          &set_pattern_instances,
          "the instances as a numpy array of lightplan.instance_dtype that views the pattern's memory (writes go into "
          "the "
          "pattern, unchecked until it is next evaluated or rendered); assign an array to replace them (with has_ids, "
          "row i "
          "keeps id i and rows beyond the old count get fresh ids)")
      .def_readonly("has_ids", &Pattern::has_ids,
                    "whether ids are identities (they key the motion with stored groups); otherwise they are 0")
      .def_property_readonly(
          "ids", &pattern_ids_view,
          "each instance's id as a uint64 numpy view of the pattern's memory (0 where has_ids is false)")
      .def_property_readonly("groups", &pattern_groups,
                             "the stored motion groups, {'fuzzifier': m, 'centres': (k, 2) array}, or None")
      .def("__len__", [](const Pattern& p) { return p.instances.size(); })
      .def("copy", [](const Pattern& p) { return Pattern(p); })
      .def("__eq__",
           [](const Pattern& a, const Pattern& b) {
             return a.width == b.width && a.height == b.height && a.shapes == b.shapes && a.instances == b.instances &&
                    a.has_ids == b.has_ids && a.groups == b.groups;
           })
      .def(
          "with_change",
          [](const Pattern& p, const ChangeSet& c) {
            check_change(c, p.instances.size(), p.shapes.size(), "change");
            Pattern out;
            apply_change(p, c, out);
            return out;
          },
          "change"_a, "this pattern with `change` applied (a new pattern)")
      .def_static(
          "from_json",
          [](const py::object& doc, const std::optional<fs::path>& base_dir, const std::string& source) {
            return pattern_from_json(json_from_python(doc, source), source, base_or_cwd(base_dir));
          },
          "doc"_a, "base_dir"_a = py::none(), "source"_a = "pattern",
          "a pattern from the public format (a JSON string or the parsed dict); relative shape paths resolve against "
          "base_dir")
      .def(
          "to_json",
          [](const Pattern& p, const std::optional<fs::path>& base_dir) {
            return pattern_to_json(p, base_or_cwd(base_dir)).dump(2);
          },
          "base_dir"_a = py::none(), "the public format as a JSON string; shape paths relative to base_dir")
      .def_static(
          "load", [](const fs::path& path) { return load_pattern(path); }, "path"_a)
      .def(
          "save", [](const Pattern& p, const fs::path& path) { save_pattern(path, p); }, "path"_a,
          "writes the pattern file atomically (shape paths relative to its folder)")
      .def("__repr__", [](const Pattern& p) {
        return "<lightplan.Pattern " + std::to_string(p.width) + "x" + std::to_string(p.height) + ", " +
               std::to_string(p.instances.size()) + " instances>";
      });
}

void bind_change_classes(py::module_& m) {
  py::class_<ChangeSet>(m, "Change", "A candidate as a change of a reference pattern: replace, remove, add.")
      .def(py::init(&make_change), "replace_index"_a = py::none(), "replace"_a = py::none(), "removed"_a = py::none(),
           "added"_a = py::none())
      .def_property_readonly("replace_index",
                             [](const ChangeSet& c) {
                               std::vector<std::int32_t> v;
                               for (const auto& r : c.replaced) v.push_back(r.first);
                               return v;
                             })
      .def_property_readonly("replace",
                             [](const ChangeSet& c) {
                               std::vector<Instance> v;
                               for (const auto& r : c.replaced) v.push_back(r.second);
                               return instances_copy(v);
                             })
      .def_readonly("removed", &ChangeSet::removed)
      .def_property_readonly("added", [](const ChangeSet& c) { return instances_copy(c.added); });

  py::class_<ChangeBatch>(
      m, "ChangeBatch",
      "Many one-instance changes from arrays: op[k] 0 replaces instance index[k] with instances[k], "
      "1 removes instance index[k], 2 adds instances[k] (op absent: all replacements).")
      .def(py::init(&make_batch), "index"_a, "instances"_a, "op"_a = py::none())
      .def("__len__", &ChangeBatch::size);
}

}  // namespace

void bind_pattern(py::module_& m) {
  m.attr("instance_dtype") = instance_dtype();
  bind_pattern_class(m);
  bind_change_classes(m);
}

}  // namespace lp::python
