// The project's errors as Python exceptions: bad input (InputError, the CLI's exit code 2) is a
// ValueError with the same one-line message; an output that cannot be written is an OSError; a
// value that cannot be converted is a TypeError.
#include <stdexcept>

#include "framework/core/error.h"
#include "python/bindings.h"

namespace lp::python {

void bind_errors(py::module_& m) {
  (void)m;
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const OutputError& e) {
      PyErr_SetString(PyExc_OSError, e.what());
    } catch (const py::cast_error& e) {
      // A value of the wrong Python type deep in an argument (pybind11 says RuntimeError).
      PyErr_SetString(PyExc_TypeError, e.what());
    }
  });
}

}  // namespace lp::python
