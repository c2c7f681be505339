#pragma once
// std::filesystem::path <-> os.PathLike for the module, in place of pybind11's own
// (pybind11/stl/filesystem.h, which must not be included beside it). pybind11 2.10's cleared
// every error of os.fspath(arg) and reported "incompatible function arguments": a Ctrl-C while
// an argument's __fspath__ ran became a TypeError, and so did __fspath__'s own OSError. Here only
// the TypeError of a value that is no path means "not this overload"; anything else is raised.
#include <filesystem>

#include <pybind11/pybind11.h>

namespace pybind11::detail {

template <>
struct type_caster<std::filesystem::path> {
  PYBIND11_TYPE_CASTER(std::filesystem::path, const_name("os.PathLike"));

  bool load(handle src, bool) {
    const object text = reinterpret_steal<object>(PyOS_FSPath(src.ptr()));  // str or bytes
    if (!text) {
      if (!PyErr_ExceptionMatches(PyExc_TypeError)) throw error_already_set();
      PyErr_Clear();
      return false;
    }
    PyObject* bytes = nullptr;  // encoded as the file system encodes names (bytes pass through)
    if (PyUnicode_FSConverter(text.ptr(), &bytes) == 0) throw error_already_set();  // e.g. a NUL in the name
    const object owned = reinterpret_steal<object>(bytes);
    value =
        std::filesystem::path(std::string(PyBytes_AS_STRING(bytes), static_cast<std::size_t>(PyBytes_GET_SIZE(bytes))));
    return true;
  }

  static handle cast(const std::filesystem::path& path, return_value_policy, handle) {
    const std::string& name = path.native();
    object text =
        reinterpret_steal<object>(PyUnicode_DecodeFSDefaultAndSize(name.data(), static_cast<ssize_t>(name.size())));
    if (!text) throw error_already_set();
    return module_::import("pathlib").attr("Path")(text).release();
  }
};

}  // namespace pybind11::detail
