// lightplan.load_guide and lightplan.load_shapes: the CLI's readers (framework/image/guide.h,
// framework/render/shape_loader.h), with numpy arrays as a second kind of guide.
#include <cmath>
#include <filesystem>
#include <optional>

#include "framework/image/guide.h"
#include "framework/pattern/pattern_io.h"
#include "framework/render/shape_loader.h"
#include "python/bindings.h"

namespace lp::python {

namespace fs = std::filesystem;
using namespace pybind11::literals;

namespace {

py::array_t<float> to_numpy(Image image) {
  auto* owned = new Image(std::move(image));
  py::capsule keep(owned, [](void* p) { delete static_cast<Image*>(p); });
  return py::array_t<float>({owned->height, owned->width}, owned->data.data(), keep);
}

// A guide array's values as floats in [0, 1]: integers scaled by their type's maximum, like the
// file readers do; floats as they are.
Image guide_pixels(const py::array& arr, int& channels) {
  if (arr.ndim() != 2 && arr.ndim() != 3)
    throw py::value_error("guide array: expected shape (height, width) or (height, width, channels), got " +
                          std::to_string(arr.ndim()) + " dimensions");
  channels = arr.ndim() == 3 ? static_cast<int>(arr.shape(2)) : 1;
  if (channels < 1 || channels > 4)
    throw py::value_error("guide array: expected 1 to 4 channels, got " + std::to_string(channels));
  if (arr.shape(0) < 1 || arr.shape(1) < 1 || arr.shape(0) > 16384 || arr.shape(1) > 16384)
    throw py::value_error("guide array: " + std::to_string(arr.shape(1)) + "x" + std::to_string(arr.shape(0)) +
                          ": each side must be in [1, 16384]");
  const char kind = arr.dtype().kind();
  double scale = 1.0;
  if (kind == 'u' && arr.itemsize() == 1) scale = 1.0 / 255.0;
  else if (kind == 'u' && arr.itemsize() == 2) scale = 1.0 / 65535.0;
  else if (kind != 'f')
    throw py::type_error("guide array: expected dtype uint8, uint16 or float, got " +
                         py::str(arr.dtype()).cast<std::string>());
  auto values = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(arr);
  Image out(static_cast<int>(arr.shape(1)), static_cast<int>(arr.shape(0)), channels);
  const double* v = values.data();
  for (std::size_t i = 0; i < out.data.size(); ++i) {
    // As objective() refuses it: a NaN would be read as 0 by the resampler and its clamp.
    if (!std::isfinite(v[i])) {
      const std::size_t px = i / static_cast<std::size_t>(channels);
      throw py::value_error("guide array: value " + py::repr(py::float_(v[i])).cast<std::string>() + " at (" +
                            std::to_string(px / static_cast<std::size_t>(out.width)) + ", " +
                            std::to_string(px % static_cast<std::size_t>(out.width)) + "): expected finite values");
    }
    out.data[i] = static_cast<float>(v[i] * scale);
  }
  return out;
}

// size=(width, height) read here: pybind11's own conversion answers an int past 2^31 with a
// many-line list of signatures.
std::optional<std::pair<int, int>> size_from(const py::object& size) {
  if (size.is_none()) return std::nullopt;
  const bool pair = (py::isinstance<py::tuple>(size) || py::isinstance<py::list>(size)) && py::len(size) == 2;
  if (!pair || !py::isinstance<py::int_>(size[py::int_(0)]) || !py::isinstance<py::int_>(size[py::int_(1)]))
    throw py::type_error("size: expected (width, height), two integers, got " +
                         py::repr(size).cast<std::string>().substr(0, 80));
  const py::object w = size[py::int_(0)], h = size[py::int_(1)];
  const py::int_ lo(1), hi(16384);
  if (w < lo || w > hi || h < lo || h > hi)
    throw py::value_error("size = (" + py::repr(w).cast<std::string>() + ", " + py::repr(h).cast<std::string>() +
                          "): expected (width, height), each in [1, 16384]");
  return std::pair<int, int>{w.cast<int>(), h.cast<int>()};
}

py::array_t<float> load_guide_py(const py::object& source, const py::object& size_obj, const std::string& channel,
                                 bool invert, const std::string& aspect) {
  const std::optional<std::pair<int, int>> size = size_from(size_obj);
  GuideOptions options;
  options.channel = parse_guide_channel(channel, "channel");
  options.aspect = parse_aspect_policy(aspect, "aspect");
  options.invert = invert;
  if (py::isinstance<py::array>(source)) {
    int channels = 1;
    const Image px = guide_pixels(source.cast<py::array>(), channels);
    const int alpha = channels == 2 ? 1 : channels == 4 ? 3 : -1;
    const int w = size ? size->first : px.width, h = size ? size->second : px.height;
    py::gil_scoped_release nogil;
    return to_numpy(
        guide_from_pixels(px.data.data(), px.width, px.height, channels, alpha, w, h, options, "guide array"));
  }
  if (!py::isinstance<py::str>(source) && !py::hasattr(source, "__fspath__"))
    throw py::type_error("load_guide: expected a path or a numpy array");
  const fs::path path = source.cast<fs::path>();
  Image image;
  {
    py::gil_scoped_release nogil;
    image = size ? load_guide(path, size->first, size->second, options) : load_guide_native(path, options);
  }
  return to_numpy(std::move(image));
}

Shapes load_shapes_py(const std::vector<std::string>& specs) {
  if (specs.empty()) throw py::value_error("load_shapes: expected at least one shape spec");
  Shapes s;
  for (std::size_t i = 0; i < specs.size(); ++i)
    s.specs.push_back(resolve_shape_spec(specs[i], fs::current_path(), "shapes[" + std::to_string(i) + "]"));
  {
    py::gil_scoped_release nogil;
    s.set = load_shapes(s.specs);
  }
  // As every front end shows a shape's warnings: here through warnings.warn (filters apply), and
  // still listed on the Shapes.
  std::vector<std::string> said;
  for (const auto& shape : s.set) said.insert(said.end(), shape->warnings.begin(), shape->warnings.end());
  std::optional<py::error_already_set> interrupt;
  warn_in_python(said, interrupt);
  return s;
}

}  // namespace

Shapes shapes_from(const py::handle& obj) {
  if (py::isinstance<Shapes>(obj)) return obj.cast<Shapes>();
  if (py::isinstance<py::str>(obj)) return load_shapes_py({obj.cast<std::string>()});
  if (!py::isinstance<py::list>(obj) && !py::isinstance<py::tuple>(obj))
    throw py::type_error("shapes: expected a lightplan.Shapes or a list of shape specs, got " +
                         py::str(py::type::of(obj).attr("__name__")).cast<std::string>());
  return load_shapes_py(spec_list(obj, "shapes"));
}

void bind_inputs(py::module_& m) {
  py::class_<Shapes>(m, "Shapes", "Elemental shapes loaded and ready to rasterize (lightplan.load_shapes).")
      .def_readonly("specs", &Shapes::specs)
      .def("__len__", [](const Shapes& s) { return s.set.size(); })
      .def_property_readonly("warnings", [](const Shapes& s) {
        std::vector<std::string> w;
        for (const auto& shape : s.set) w.insert(w.end(), shape->warnings.begin(), shape->warnings.end());
        return w;
      });
  m.def(
      "load_guide", &load_guide_py, "source"_a, "size"_a = py::none(), "channel"_a = "luminance", "invert"_a = false,
      "aspect"_a = "refuse",
      "A guide as a float32 array (height, width) of V in [0, 1], from an image file or a numpy array (uint8, uint16 "
      "or "
      "float; grey, grey+alpha, RGB or RGBA), reduced to one channel (luminance, red, green, blue, alpha), optionally "
      "inverted, and resampled to size=(width, height) (aspect: refuse, stretch, crop, pad).");
  m.def("load_shapes", &load_shapes_py, "specs"_a,
        "Shapes from specs: builtin:triangle|square|circle|leaf or .gltf .glb .fbx .obj .dae .ply .stl .3ds paths "
        "(relative to the working folder).");
}

}  // namespace lp::python
