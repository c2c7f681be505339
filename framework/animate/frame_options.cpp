#include "framework/animate/frame_options.h"

#include <cstdlib>

#include "framework/core/error.h"
#include "framework/core/rng.h"

namespace lp {

Color parse_color_json(const Json& v, const std::string& source, const std::string& pointer) {
  const std::string expected = ": is not a colour (expected \"#rrggbb\" or [r, g, b] with values in [0, 1])";
  Color c{};
  if (v.is_string()) {
    const std::string t = v.get<std::string>();
    bool ok = t.size() == 7 && t[0] == '#';
    for (int k = 0; ok && k < 3; ++k) {
      char* end = nullptr;
      const std::string hex = t.substr(1 + 2 * k, 2);
      const long n = std::strtol(hex.c_str(), &end, 16);
      ok = *end == '\0' && std::isxdigit(static_cast<unsigned char>(hex[0])) && std::isxdigit(static_cast<unsigned char>(hex[1]));
      c[k] = static_cast<float>(n) / 255.0f;
    }
    if (!ok) fail_input(source, pointer + " = " + json_excerpt(v) + expected);
    return c;
  }
  if (!v.is_array() || v.size() != 3) fail_input(source, pointer + " = " + json_excerpt(v) + expected);
  for (int k = 0; k < 3; ++k) {
    if (!v[k].is_number()) fail_input(source, pointer + " = " + json_excerpt(v) + expected);
    const double x = v[k].get<double>();
    if (!(x >= 0.0 && x <= 1.0)) fail_input(source, pointer + " = " + json_excerpt(v) + expected);
    c[k] = static_cast<float>(x);
  }
  return c;
}

namespace {

std::vector<Color> color_list(ObjectReader& r, const std::string& key, std::size_t exact) {
  std::vector<Color> out;
  const Json* v = r.find(key);
  if (!v) return out;
  if (!v->is_array() || v->empty() || (exact && v->size() != exact))
    r.fail(key, exact ? "must be a list of " + std::to_string(exact) + " colours" : "must be a non-empty list of colours");
  for (std::size_t i = 0; i < v->size(); ++i) out.push_back(parse_color_json((*v)[i], r.source(), pointer_join(r.pointer(key), i)));
  return out;
}

}  // namespace

FrameOptions parse_frame_options(const Json* block, const std::string& source) {
  FrameOptions o;
  if (!block) return o;
  if (!block->is_object()) fail_input(source, "/frames = " + json_excerpt(*block) + ": must be an object");
  ObjectReader r(*block, source, "/frames");
  o.palette = color_list(r, "palette", 0);
  o.color_range = color_list(r, "color_range", 2);
  if (!o.palette.empty() && !o.color_range.empty()) r.fail("color_range", "cannot be combined with /frames/palette");
  const bool mask = r.boolean("mask", false);
  if (mask) {
    for (const char* k : {"palette", "color_range", "foreground", "background"})
      if (r.has(k)) r.fail(k, "cannot be combined with /frames/mask (a mask is black shapes on white)");
    o.style.background = {1.0f, 1.0f, 1.0f};
    o.style.foreground = {0.0f, 0.0f, 0.0f};
    o.style.use_instance_colors = false;
  }
  if (const Json* b = r.find("background")) o.style.background = parse_color_json(*b, source, r.pointer("background"));
  if (const Json* f = r.find("foreground")) {
    if (!o.palette.empty() || !o.color_range.empty()) r.fail("foreground", "cannot be combined with a palette or color_range");
    o.style.foreground = parse_color_json(*f, source, r.pointer("foreground"));
    o.style.use_instance_colors = false;
  }
  o.style.opacity = static_cast<float>(r.number("opacity", 1.0));
  if (!(o.style.opacity > 0.0f && o.style.opacity <= 1.0f)) r.fail("opacity", "must be in (0, 1]");
  const std::string blend = r.string("blend", "over");
  if (blend == "over") o.style.blend = Blend::Over;
  else if (blend == "add") o.style.blend = Blend::Add;
  else r.fail("blend", "must be \"over\" or \"add\"");
  const long long sub = r.integer("subsamples", 4);
  if (sub < 1 || sub > 64) r.fail("subsamples", "must be in [1, 64]");
  o.style.subsamples = static_cast<int>(sub);
  o.format = r.string("format", "png");
  if (o.format == "tiff") o.format = "tif";
  if (o.format != "png" && o.format != "exr" && o.format != "tif") r.fail("format", "must be \"png\", \"exr\", \"tif\" or \"tiff\"");
  o.name = r.string("name", "frame");
  if (o.name.empty() || o.name.find_first_of("/\\%") != std::string::npos || o.name == "." || o.name == "..")
    r.fail("name", "must be a plain file name prefix (no '/', '\\' or '%')");
  const long long start = r.integer("start_number", 1);
  if (start < 0 || start > 100'000'000) r.fail("start_number", "must be in [0, 100000000]");
  o.start_number = static_cast<int>(start);
  o.preset = r.string("preset", o.preset);
  static const char* presets[] = {"ultrafast", "superfast", "veryfast", "faster", "fast", "medium", "slow", "slower", "veryslow"};
  bool known = false;
  for (const char* p : presets) known |= o.preset == p;
  if (!known) r.fail("preset", "must be a libx264 preset: ultrafast, superfast, veryfast, faster, fast, medium, slow, slower, veryslow");
  const long long crf = r.integer("crf", o.crf);
  if (crf < 0 || crf > 51) r.fail("crf", "must be in [0, 51]");
  o.crf = static_cast<int>(crf);
  r.finish();
  return o;
}

void apply_colors(Pattern& pattern, const FrameOptions& o, std::uint64_t seed) {
  if (o.palette.empty() && o.color_range.empty()) return;
  for (std::size_t i = 0; i < pattern.instances.size(); ++i) {
    Stream s(seed, i, 0, Purpose::Colour);
    Color& c = pattern.instances[i].color;
    if (!o.palette.empty()) {
      c = o.palette[s.below(static_cast<std::uint32_t>(o.palette.size()))];
    } else {
      const float t = static_cast<float>(s.uniform());
      for (int k = 0; k < 3; ++k) c[k] = o.color_range[0][k] + t * (o.color_range[1][k] - o.color_range[0][k]);
    }
  }
}

}  // namespace lp
