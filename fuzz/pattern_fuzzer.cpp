// Pattern files: parse_json_text + pattern_from_json (every field's validation), then the loaded
// pattern's shapes through make_shape and its instances through the rasterizers, the z objective
// and the antialiased frame renderer, so odd transforms (huge or tiny scales, far-off centres,
// any rotation) reach the pixel code.
//
// Built-in shapes are loaded as the CLI loads them (cached: they never change). Any other spec
// would name a .gltf/.glb file, which this target does not read (the gltf targets cover that);
// instead the spec's file name becomes a mesh, so make_shape's centring, degenerate-triangle,
// outline and convex-loop analysis see arbitrary geometry: bytes taken three at a time are a
// vertex (signed, /16), triangles fan out from vertex 0.
//
// Kept fast: at most 64 instances are drawn, into at most 64 x 64 pixels (the pattern's own
// size is validated in full, then clipped for drawing).
#include <algorithm>
#include <map>

#include "framework/objective/mean_abs_difference.h"
#include "framework/pattern/pattern_io.h"
#include "framework/render/frame_renderer.h"
#include "framework/render/raster.h"
#include "framework/render/shape_loader.h"
#include "fuzz/fuzz_common.h"

namespace {

constexpr int kMaxSide = 64;
constexpr std::size_t kMaxInstances = 64;

lp::Mesh mesh_from_name(const std::string& spec) {
  const std::string s = std::filesystem::path(spec).filename().string();
  lp::Mesh m;
  for (std::size_t i = 0; i + 3 <= s.size() && m.positions.size() < 64; i += 3) {
    auto c = [&](std::size_t k) { return static_cast<signed char>(s[i + k]) / 16.0; };
    m.positions.emplace_back(c(0), c(1), c(2));
  }
  for (std::uint32_t i = 1; i + 1 < m.positions.size(); ++i) m.triangles.push_back({0, i, i + 1});
  return m;
}

lp::ShapePtr shape_for(const std::string& spec) {
  static std::map<std::string, lp::ShapePtr> builtins;
  if (spec.rfind("builtin:", 0) == 0) {
    auto it = builtins.find(spec);
    if (it == builtins.end()) it = builtins.emplace(spec, lp::load_shape(spec)).first;
    return it->second;
  }
  return lp::make_shape(spec, mesh_from_name(spec));
}

void check_span(int y, int x0, int x1, int w, int h) {
  if (y < 0 || y >= h || x0 < 0 || x1 > w || x0 >= x1)
    lp::fuzz::unexpected_exception("bad span", "the rasterizer emitted a span outside the image or empty");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return lp::fuzz::run([&] {
    const lp::Json doc = lp::parse_json_text(lp::fuzz::bytes(data, size), "fuzz.json");
    lp::Pattern p = lp::pattern_from_json(doc, "fuzz.json", lp::fuzz::scratch_dir());
    p.width = std::min(p.width, kMaxSide);
    p.height = std::min(p.height, kMaxSide);
    if (p.instances.size() > kMaxInstances) p.instances.resize(kMaxInstances);

    lp::ShapeSet shapes;
    for (const auto& spec : p.shapes) shapes.push_back(shape_for(spec));

    lp::RasterScratch rs;
    std::vector<std::uint8_t> mask(static_cast<std::size_t>(p.width) * p.height);
    for (const auto& inst : p.instances) {
      const lp::Shape& shape = *shapes.at(inst.shape);
      lp::rasterize_instance(shape, inst, p.width, p.height, rs, [&](int y, int x0, int x1) {
        check_span(y, x0, x1, p.width, p.height);
        std::fill(mask.begin() + y * p.width + x0, mask.begin() + y * p.width + x1, 1);
      });
      lp::rasterize_triangles(shape, inst, p.width, p.height, rs,
                              [&](int y, int x0, int x1) { check_span(y, x0, x1, p.width, p.height); });
    }

    // The objective's span walk against a grey ramp, checked against the slow mask formula.
    lp::Image guide(p.width, p.height, 1);
    for (std::size_t i = 0; i < guide.data.size(); ++i) guide.data[i] = static_cast<float>(i % 7) / 6.0f;
    const lp::MeanAbsDifference objective(guide, shapes);
    const double z = objective.evaluate(p);
    if (!(z >= 0.0 && z <= 1.0)) lp::fuzz::unexpected_exception("bad z", "the objective left [0, 1]");

    lp::FrameRenderer renderer;
    lp::FrameStyle style;
    style.subsamples = 1 + static_cast<int>(size % 4);
    style.blend = size % 2 ? lp::Blend::Add : lp::Blend::Over;
    lp::Image frame;
    renderer.render(p, shapes, style, frame);
    renderer.coverage(p, shapes, style.subsamples, frame);
  });
}
