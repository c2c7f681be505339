#include "framework/render/svg.h"

#include <cstdio>
#include <map>

#include "framework/core/error.h"
#include "framework/core/json_reader.h"
#include "framework/render/raster.h"

namespace lp {

namespace {

std::string hex_colour(const std::array<float, 3>& c) {
  char s[8];
  auto byte = [](float v) { return static_cast<int>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f)); };
  std::snprintf(s, sizeof s, "#%02x%02x%02x", byte(c[0]), byte(c[1]), byte(c[2]));
  return s;
}

// The outline's edges chained into closed loops of vertex indices (an edge's direction does not
// matter to even-odd filling).
std::vector<std::vector<std::uint32_t>> outline_loops(const Shape& shape) {
  std::multimap<std::uint32_t, std::size_t> at;  // vertex -> edges touching it
  for (std::size_t e = 0; e < shape.outline.size(); ++e) {
    at.emplace(shape.outline[e][0], e);
    at.emplace(shape.outline[e][1], e);
  }
  std::vector<bool> used(shape.outline.size(), false);
  std::vector<std::vector<std::uint32_t>> loops;
  for (std::size_t start = 0; start < shape.outline.size(); ++start) {
    if (used[start]) continue;
    used[start] = true;
    std::vector<std::uint32_t> loop = {shape.outline[start][0]};
    std::uint32_t v = shape.outline[start][1];
    while (v != loop.front()) {
      loop.push_back(v);
      std::size_t next = shape.outline.size();
      for (auto [it, end] = at.equal_range(v); it != end; ++it)
        if (!used[it->second]) {
          next = it->second;
          break;
        }
      if (next == shape.outline.size()) break;  // open chain: closed by the path's Z
      used[next] = true;
      v = shape.outline[next][0] == v ? shape.outline[next][1] : shape.outline[next][0];
    }
    loops.push_back(std::move(loop));
  }
  return loops;
}

void put_coord(std::string& s, double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.3f", v);
  s += b;
}

}  // namespace

std::string pattern_svg(const Pattern& p, const ShapeSet& shapes, const SvgStyle& style, const std::string& source) {
  std::vector<std::vector<std::vector<std::uint32_t>>> loops(shapes.size());
  std::vector<bool> used(shapes.size(), false);
  for (const Instance& in : p.instances) used[static_cast<std::size_t>(in.shape)] = true;
  for (std::size_t k = 0; k < shapes.size(); ++k) {
    if (!used[k]) continue;
    if (shapes[k]->outline.empty())
      fail_input(source, pointer_join("/shapes", k) + " = \"" + shapes[k]->spec +
                             "\": is not a flat shape with an outline "
                             "(a 3D mesh, or overlapping triangles), so an SVG cannot hold its silhouette; render it "
                             "as .png, .tif or .exr");
    loops[k] = outline_loops(*shapes[k]);
  }
  std::string s = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  const std::string w = std::to_string(p.width), h = std::to_string(p.height);
  s += "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + w + "\" height=\"" + h + "\" viewBox=\"0 0 " + w + " " +
       h + "\">\n";
  if (style.background)
    s += "<rect id=\"background\" width=\"" + w + "\" height=\"" + h + "\" fill=\"" + hex_colour(*style.background) +
         "\"/>\n";
  for (std::size_t i = 0; i < p.instances.size(); ++i) {
    const Instance& in = p.instances[i];
    const InstanceTransform t = instance_transform(in);
    const auto& positions = shapes[static_cast<std::size_t>(in.shape)]->mesh.positions;
    s += "<path id=\"instance_" + std::to_string(i) + "\" fill=\"" +
         hex_colour(style.use_instance_colors ? in.color : style.foreground) + "\" fill-rule=\"evenodd\" d=\"";
    for (const auto& loop : loops[static_cast<std::size_t>(in.shape)]) {
      for (std::size_t k = 0; k < loop.size(); ++k) {
        const Eigen::Vector2d q = t.linear * positions[loop[k]] + t.offset;
        s += k == 0 ? "M" : " L";
        put_coord(s, q.x());
        s += ' ';
        put_coord(s, q.y());
      }
      s += " Z";
    }
    s += "\"/>\n";
  }
  s += "</svg>\n";
  return s;
}

}  // namespace lp
