#include "python/bindings.h"
namespace lp::python {
void bind_optimize(py::module_& m) { (void)m; }
}
