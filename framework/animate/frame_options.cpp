#include "framework/animate/frame_options.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "framework/core/error.h"
#include "framework/core/option_collector.h"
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
      ok = *end == '\0' && std::isxdigit(static_cast<unsigned char>(hex[0])) &&
           std::isxdigit(static_cast<unsigned char>(hex[1]));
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

Json color_json(const Color& c) {
  char hex[8];
  bool exact = true;
  for (float v : c) exact = exact && v * 255.0f == std::round(v * 255.0f);
  if (!exact) return Json::array({c[0], c[1], c[2]});
  std::snprintf(hex, sizeof hex, "#%02x%02x%02x", static_cast<int>(std::lround(c[0] * 255.0f)),
                static_cast<int>(std::lround(c[1] * 255.0f)), static_cast<int>(std::lround(c[2] * 255.0f)));
  return hex;
}

std::vector<Color> read_color_list(const Json& v, const OptionAt& at, std::size_t exact) {
  if (!v.is_array() || v.empty() || (exact && v.size() != exact))
    at.fail(exact ? "must be a list of " + std::to_string(exact) + " colours" : "must be a non-empty list of colours");
  std::vector<Color> out;
  for (std::size_t i = 0; i < v.size(); ++i)
    out.push_back(parse_color_json(v[i], at.source(), pointer_join(at.pointer(), i)));
  return out;
}

FrameOptions parse_frame_options(const Json* block, const std::string& source) {
  FrameOptions o;
  if (!block) return o;
  if (!block->is_object()) fail_input(source, "/frames = " + json_excerpt(*block) + ": must be an object");
  OptionReader reader(*block, source, "/frames");
  ObjectReader& r = reader.reader();
  // Keys that exclude each other are refused before any is read.
  if (r.has("palette") && r.has("color_range")) r.fail("color_range", "cannot be combined with /frames/palette");
  if (r.has("mask") && (*block)["mask"] == true)
    for (const char* k : {"palette", "color_range", "foreground", "background"})
      if (r.has(k)) r.fail(k, "cannot be combined with /frames/mask (a mask is black shapes on white)");
  if (r.has("binary") && (*block)["binary"] == true)
    for (const char* k :
         {"palette", "color_range", "foreground", "background", "mask", "opacity", "blend", "subsamples"})
      if (r.has(k))
        r.fail(k, "cannot be combined with /frames/binary (binary frames are the coverage the objective scores)");
  o.describe(reader);
  if (o.mask) {
    o.style.background = {1.0f, 1.0f, 1.0f};
    o.style.foreground = {0.0f, 0.0f, 0.0f};
    o.style.use_instance_colors = false;
  }
  if (o.format == "tiff") o.format = "tif";
  if (o.name.empty() || o.name.find_first_of("/\\%") != std::string::npos || o.name == "." || o.name == "..")
    r.fail("name", "must be a plain file name prefix (no '/', '\\' or '%')");
  reader.finish();
  return o;
}

std::vector<SectionSpec> frames_sections() {
  return collect_sections<FrameOptions>(
      {.id = "frames",
       .pointer = "/frames",
       .title = "Frames",
       .help = "How posed patterns become pictures and files (animate). Instance colour draws come from "
               "Stream(seed, instance, 0, Purpose::Colour)."});
}

void apply_colors(Pattern& pattern, const FrameOptions& o, std::uint64_t seed) {
  if (o.palette.empty() && o.color_range.empty()) return;
  // Keyed like the motion: by identity where the pattern moves by identity, so deleting one
  // instance leaves every other one's colour too.
  const bool by_id = has_identity_motion(pattern);
  for (std::size_t i = 0; i < pattern.instances.size(); ++i) {
    Stream s(seed, by_id ? pattern.instances[i].id : i, 0, Purpose::Colour);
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
