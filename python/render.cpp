// lightplan.render: the binary coverage the objectives score (as `lightplan render --binary`), or
// the antialiased colour render `lightplan render` writes, as numpy arrays.
#include <array>
#include <optional>

#include "framework/image/colour.h"
#include "framework/objective/mean_abs_difference.h"
#include "framework/render/frame_renderer.h"
#include "framework/render/linear_light.h"
#include "framework/render/shape_loader.h"
#include "python/bindings.h"

namespace lp::python {

using namespace pybind11::literals;

namespace {

std::array<float, 3> colour(const std::array<double, 3>& c, const char* what) {
  for (double v : c)
    if (!(v >= 0.0 && v <= 1.0)) throw py::value_error(std::string(what) + ": each of r, g, b must be in [0, 1]");
  return {static_cast<float>(c[0]), static_cast<float>(c[1]), static_cast<float>(c[2])};
}

py::array render_py(const Pattern& pattern, bool binary, const py::object& shapes_obj,
                    const std::array<double, 3>& background, const std::optional<std::array<double, 3>>& foreground,
                    int subsamples) {
  const Shapes shapes = shapes_obj.is_none() ? shapes_from(py::cast(pattern.shapes)) : shapes_from(shapes_obj);
  check_pattern(pattern, shapes.set.size(), 0, 0, "pattern");
  if (binary) {
    py::array_t<std::uint8_t> out({pattern.height, pattern.width});
    std::uint8_t* dst = out.mutable_data();
    py::gil_scoped_release nogil;
    RasterScratch scratch;
    const std::vector<std::uint8_t> mask = render_mask(pattern, shapes.set, scratch);
    std::copy(mask.begin(), mask.end(), dst);
    return out;
  }
  if (subsamples < 1 || subsamples > 64)
    throw py::value_error("subsamples = " + std::to_string(subsamples) + ": must be in [1, 64]");
  FrameStyle style;
  style.background = colour(background, "background");
  if (foreground) {
    style.use_instance_colors = false;
    style.foreground = colour(*foreground, "foreground");
  }
  style.subsamples = subsamples;
  py::array_t<float> out({pattern.height, pattern.width, 3});
  float* dst = out.mutable_data();
  py::gil_scoped_release nogil;
  // As `lightplan render`: rendered in linear light, returned as the PNG holds it (sRGB).
  Pattern linear = pattern;
  to_linear_light(linear);
  FrameRenderer renderer;
  Image image;
  renderer.render(linear, shapes.set, to_linear_light(style), image);
  for (std::size_t i = 0; i < image.data.size(); ++i) dst[i] = linear_to_srgb(image.data[i]);
  return out;
}

}  // namespace

void bind_render(py::module_& m) {
  m.def(
      "render", &render_py, "pattern"_a, "binary"_a = true, "shapes"_a = py::none(),
      "background"_a = std::array<double, 3>{0, 0, 0}, "foreground"_a = py::none(), "subsamples"_a = 4,
      "binary=True: the exact coverage the objectives score, uint8 (height, width), 1 where covered. binary=False: the "
      "antialiased colour render of `lightplan render`, float32 (height, width, 3) sRGB values. shapes: a "
      "lightplan.Shapes for the pattern's shape indices (default: its own shapes, loaded now).");
}

}  // namespace lp::python
