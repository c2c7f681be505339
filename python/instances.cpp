// Instances between numpy and C++: the structured dtype laid over Instance, and the conversion of
// either accepted array form into Instances with every size and dtype checked.
#include <cstddef>
#include <cstring>

#include "framework/pattern/pattern_io.h"
#include "python/bindings.h"

namespace lp::python {

static_assert(sizeof(Instance) == 72 && offsetof(Instance, x) == 0 && offsetof(Instance, y) == 8 &&
                  offsetof(Instance, scale) == 16 && offsetof(Instance, rotation) == 24 &&
                  offsetof(Instance, shape) == 48 && offsetof(Instance, color) == 52 && offsetof(Instance, id) == 64,
              "instance_dtype() describes this layout");

py::dtype instance_dtype() {
  // Made once and never freed: a static py::object would be destroyed after the interpreter.
  static const py::dtype* dtype = [] {
    py::module_ np = py::module_::import("numpy");
    py::dict spec;
    // The id (bytes 64-71) is left out of the named fields, so rows written as 6-tuples, as
    // before identities, still fit; Pattern.ids views it.
    spec["names"] = py::make_tuple("x", "y", "scale", "rotation", "shape", "color");
    spec["formats"] = py::make_tuple("<f8", "<f8", "<f8", py::make_tuple("<f8", 3), "<i4", py::make_tuple("<f4", 3));
    spec["offsets"] = py::make_tuple(0, 8, 16, 24, 48, 52);
    spec["itemsize"] = 72;
    return new py::dtype(np.attr("dtype")(spec));
  }();
  return *dtype;
}

void check_instance_count(std::size_t count, const std::string& what) {
  const std::size_t limit = default_max_instances();
  if (count > limit)
    throw py::value_error(what + ": " + std::to_string(count) + " instances, more than the limit of " +
                          std::to_string(limit) + " (LIGHTPLAN_MEMORY_BUDGET, docs/limits.md)");
}

std::vector<Instance> instances_from(const py::handle& obj, const std::string& what) {
  py::module_ np = py::module_::import("numpy");
  if (obj.is_none()) return {};
  py::array arr =
      py::isinstance<py::array>(obj) ? py::reinterpret_borrow<py::array>(obj) : py::array(np.attr("asarray")(obj));
  // numpy packs the dtype (drops the id's 8 bytes) in concatenate and friends: the same fields
  // in the same order are the same rows.
  if (!arr.dtype().equal(instance_dtype()) && arr.dtype().attr("names").equal(instance_dtype().attr("names")))
    arr = arr.attr("astype")(instance_dtype());
  if (arr.dtype().equal(instance_dtype())) {
    if (arr.ndim() > 1)
      throw py::value_error(what + ": expected a 1-D array of instances, got " + std::to_string(arr.ndim()) +
                            " dimensions");
    check_instance_count(static_cast<std::size_t>(arr.size()), what);  // before a row is copied
    py::array c = np.attr("ascontiguousarray")(arr);
    std::vector<Instance> out(static_cast<std::size_t>(c.size()));
    if (!out.empty()) std::memcpy(out.data(), c.data(), out.size() * sizeof(Instance));
    // The id bytes are outside the dtype's fields: numpy leaves them unset in arrays it builds.
    for (Instance& in : out) in.id = 0;
    return out;
  }
  const char kind = arr.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw py::type_error(what +
                         ": expected an array of lightplan.instance_dtype or of numbers (x, y, scale, rx, ry, rz, "
                         "shape, r, g, b per row), got dtype " +
                         py::str(arr.dtype()).cast<std::string>());
  if (arr.ndim() == 1 && arr.shape(0) == 10) arr = arr.attr("reshape")(1, 10);
  if (arr.ndim() == 1 && arr.shape(0) == 0) return {};
  if (arr.ndim() != 2 || arr.shape(1) != 10)
    throw py::value_error(what + ": expected shape (N, 10): x, y, scale, rx, ry, rz, shape, r, g, b per row; got " +
                          py::str(arr.attr("shape")).cast<std::string>());
  check_instance_count(static_cast<std::size_t>(arr.shape(0)), what);  // before a row is copied
  auto rows = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(arr);
  if (!rows) throw py::type_error(what + ": cannot read the array as float64");
  auto r = rows.unchecked<2>();
  std::vector<Instance> out(static_cast<std::size_t>(r.shape(0)));
  for (py::ssize_t i = 0; i < r.shape(0); ++i) {
    Instance& inst = out[static_cast<std::size_t>(i)];
    inst.x = r(i, 0), inst.y = r(i, 1), inst.scale = r(i, 2);
    inst.rotation = {r(i, 3), r(i, 4), r(i, 5)};
    const double s = r(i, 6);
    if (!(s >= 0.0 && s < 2147483647.0) || s != static_cast<double>(static_cast<int>(s)))
      throw py::value_error(what + "[" + std::to_string(i) + "].shape = " + py::str(py::float_(s)).cast<std::string>() +
                            ": must be a whole number >= 0");
    inst.shape = static_cast<int>(s);
    inst.color = {static_cast<float>(r(i, 7)), static_cast<float>(r(i, 8)), static_cast<float>(r(i, 9))};
  }
  return out;
}

}  // namespace lp::python
