// A front end's warnings said in Python (bindings.h): through warnings.warn, so that filters,
// -W error included, reach them, but never in place of a Ctrl-C. With warnings made errors the
// first warning raised, replacing the KeyboardInterrupt the run had kept (or the one pending
// since the GIL was released): the user's interrupt was lost to a warning about the input.
#include "python/bindings.h"

namespace lp::python {

void warn_in_python(const std::vector<std::string>& lines, std::optional<py::error_already_set>& interrupt) {
  if (!interrupt && PyErr_CheckSignals() != 0) interrupt.emplace();  // fetches the KeyboardInterrupt
  for (const std::string& line : lines) {
    if (PyErr_WarnEx(PyExc_UserWarning, line.c_str(), 1) == 0) continue;
    if (!interrupt) throw py::error_already_set();  // a warning made an error
    PyErr_Clear();  // the interrupt is what was asked for: the rest go unsaid, as Python drops them
    break;
  }
  if (interrupt) throw std::move(*interrupt);
}

}  // namespace lp::python
