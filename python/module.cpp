// `import lightplan`: the C++ core as a Python module (docs/python.md).
#include "python/bindings.h"
#include "strategies/registry.h"
#include "framework/objective/objective_registry.h"

PYBIND11_MODULE(lightplan, m) {
  namespace py = pybind11;
  m.doc() =
      "lightplan: shape patterns that render a guide image (Rendering Artistic Light Patterns). See docs/python.md.";
  lp::python::bind_errors(m);
  lp::python::bind_pattern(m);
  lp::python::bind_inputs(m);
  lp::python::bind_render(m);
  lp::python::bind_objective(m);
  lp::python::bind_optimize(m);
  m.def("objective_names", &lp::objective_names, "The registered objectives' types.");
  m.def("strategy_names", &lp::strategy_names, "The registered strategies' types.");
}
