// What every instance, pattern and change from Python must satisfy before C++ reads it: the
// pattern file's own rules (framework/pattern/pattern_io.cpp), checked here because arrays do
// not pass through that reader.
#include <algorithm>
#include <cmath>
#include <string>

#include "framework/core/error.h"
#include "python/bindings.h"

namespace lp::python {

namespace {

// Beyond this a coordinate means nothing on a 16384-pixel canvas, and the rasterizer's integer
// rows could overflow.
constexpr double kMaxMagnitude = 1e7;

[[noreturn]] void fail(const std::string& what, const std::string& field, double v, const std::string& expected) {
  throw py::value_error(what + "." + field + " = " + quote_number(v) + ": " + expected);
}

void check_number(const std::string& what, const std::string& field, double v) {
  if (!std::isfinite(v) || std::fabs(v) > kMaxMagnitude) fail(what, field, v, "must be finite, within +-1e7");
}

void check_finite(const py::handle& obj, const std::string& pointer, const std::string& source) {
  if (py::isinstance<py::float_>(obj)) {
    const double v = obj.cast<double>();
    if (!std::isfinite(v))
      throw py::value_error(source + ": " + (pointer.empty() ? "/" : pointer) + " = " +
                            py::repr(obj).cast<std::string>() +
                            ": must be a finite number (JSON has no NaN or infinity)");
  } else if (py::isinstance<py::dict>(obj)) {
    for (auto item : py::reinterpret_borrow<py::dict>(obj))
      check_finite(item.second, pointer + "/" + py::str(item.first).cast<std::string>(), source);
  } else if (py::isinstance<py::list>(obj) || py::isinstance<py::tuple>(obj)) {
    std::size_t k = 0;
    for (py::handle v : obj) check_finite(v, pointer + "/" + std::to_string(k++), source);
  }
}

}  // namespace

std::string json_text(const py::handle& obj, const std::string& source) {
  check_finite(obj, "", source);
  return py::module_::import("json").attr("dumps")(obj).cast<std::string>();
}

std::vector<std::string> spec_list(const py::handle& obj, const std::string& what) {
  const bool sequence = py::isinstance<py::list>(obj) || py::isinstance<py::tuple>(obj);
  std::vector<std::string> specs;
  if (sequence)
    for (py::handle v : obj) {
      if (!py::isinstance<py::str>(v)) break;
      specs.push_back(v.cast<std::string>());
    }
  if (!sequence || specs.size() != py::len(obj))
    throw py::type_error(what + ": expected a list of shape specs (strings such as 'builtin:circle'), got " +
                         py::repr(obj).cast<std::string>().substr(0, 80));
  return specs;
}

bool instance_ok(const Instance& inst, std::size_t shape_count) {
  auto fine = [](double v) { return std::isfinite(v) && std::fabs(v) <= kMaxMagnitude; };
  return fine(inst.x) && fine(inst.y) && fine(inst.scale) && inst.scale > 0.0 && fine(inst.rotation[0]) &&
         fine(inst.rotation[1]) && fine(inst.rotation[2]) && inst.shape >= 0 &&
         static_cast<std::size_t>(inst.shape) < shape_count && inst.color[0] >= 0.0f && inst.color[0] <= 1.0f &&
         inst.color[1] >= 0.0f && inst.color[1] <= 1.0f && inst.color[2] >= 0.0f && inst.color[2] <= 1.0f;
}

void check_instance(const Instance& inst, std::size_t shape_count, const std::string& what, std::int64_t index) {
  // The fast test first: every evaluation from Python passes here, and the message's name is
  // built only for a failure.
  if (instance_ok(inst, shape_count)) return;
  const std::string name = index < 0 ? what : what + "[" + std::to_string(index) + "]";
  check_number(name, "x", inst.x);
  check_number(name, "y", inst.y);
  check_number(name, "scale", inst.scale);
  if (!(inst.scale > 0.0)) fail(name, "scale", inst.scale, "must be > 0 (pixels)");
  for (int k = 0; k < 3; ++k) check_number(name, "rotation[" + std::to_string(k) + "]", inst.rotation[k]);
  if (inst.shape < 0 || static_cast<std::size_t>(inst.shape) >= shape_count)
    fail(name, "shape", inst.shape, "must index the shapes (0.." + std::to_string(shape_count - 1) + ")");
  for (int k = 0; k < 3; ++k)
    if (!(inst.color[k] >= 0.0f && inst.color[k] <= 1.0f))
      fail(name, "color[" + std::to_string(k) + "]", inst.color[k], "must be in [0, 1]");
}

void check_pattern(const Pattern& pattern, std::size_t shape_count, int width, int height, const std::string& what) {
  if (width > 0 && (pattern.width != width || pattern.height != height))
    throw py::value_error(what + " is " + std::to_string(pattern.width) + "x" + std::to_string(pattern.height) +
                          ", the objective " + std::to_string(width) + "x" + std::to_string(height));
  const std::string instances = what + ".instances";
  for (std::size_t i = 0; i < pattern.instances.size(); ++i)
    check_instance(pattern.instances[i], shape_count, instances, static_cast<std::int64_t>(i));
  if (!pattern.has_ids) return;
  // Identities key the motion: two instances with one id would move as one.
  std::vector<std::pair<std::uint64_t, std::size_t>> order(pattern.instances.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = {pattern.instances[i].id, i};
  std::sort(order.begin(), order.end());
  for (std::size_t k = 1; k < order.size(); ++k) {
    if (order[k].first != order[k - 1].first) continue;
    const auto [a, b] = std::minmax(order[k].second, order[k - 1].second);
    throw py::value_error(instances + "[" + std::to_string(b) + "].id = " + std::to_string(order[k].first) +
                          ": duplicate of " + instances + "[" + std::to_string(a) +
                          "].id (each instance has its own identity)");
  }
  for (std::size_t i = 0; i < order.size(); ++i)
    if (pattern.instances[i].id > kMaxInstanceId)
      throw py::value_error(instances + "[" + std::to_string(i) + "].id = " + std::to_string(pattern.instances[i].id) +
                            ": must be at most " + std::to_string(kMaxInstanceId));
}

void check_change(const ChangeSet& change, std::size_t reference_size, std::size_t shape_count,
                  const std::string& what) {
  auto index = [&](std::int64_t i, std::int64_t previous, const std::string& list) {
    if (i < 0 || static_cast<std::size_t>(i) >= reference_size)
      throw py::value_error(what + "." + list + ": index " + std::to_string(i) + " is outside the reference's " +
                            std::to_string(reference_size) + " instances");
    if (i <= previous) throw py::value_error(what + "." + list + ": indices must ascend without repeats");
  };
  std::int64_t previous = -1;
  for (const auto& [i, inst] : change.replaced) {
    index(i, previous, "replaced");
    previous = i;
    check_instance(inst, shape_count, what + ".replaced", i);
  }
  previous = -1;
  for (std::int32_t i : change.removed) {
    index(i, previous, "removed");
    previous = i;
  }
  for (const auto& [i, inst] : change.replaced)
    if (std::binary_search(change.removed.begin(), change.removed.end(), i))
      throw py::value_error(what + ": instance " + std::to_string(i) + " is both replaced and removed");
  for (std::size_t k = 0; k < change.added.size(); ++k)
    check_instance(change.added[k], shape_count, what + ".added", static_cast<std::int64_t>(k));
  check_instance_count(reference_size - change.removed.size() + change.added.size(), what + " applied");
}

}  // namespace lp::python
