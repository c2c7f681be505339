#include "framework/export/export_options.h"

#include <cmath>

#include "framework/core/error.h"

namespace lp {

std::string metres_per_pixel_problem(double m) {
  return std::isfinite(m) && m > 0.0 && m <= 1e6 ? "" : "must be a length in metres, > 0 and <= 1e6";
}

std::string fps_problem(double fps) { return std::isfinite(fps) && fps > 0.0 && fps <= 1000.0 ? "" : "must be in (0, 1000]"; }

ExportOptions parse_export_options(const Json* block, const std::string& source) {
  ExportOptions o;
  if (!block) return o;
  if (!block->is_object()) fail_input(source, "/export = " + json_excerpt(*block) + ": must be an object");
  ObjectReader r(*block, source, "/export");
  o.metres_per_pixel = r.number("metres_per_pixel", o.metres_per_pixel);
  if (const auto p = metres_per_pixel_problem(o.metres_per_pixel); !p.empty()) r.fail("metres_per_pixel", p);
  if (r.has("fps")) {
    o.fps = r.number("fps");
    o.fps_given = true;
    if (const auto p = fps_problem(o.fps); !p.empty()) r.fail("fps", p);
  }
  const std::string motion = r.string("motion", "animation");
  if (motion == "animation") o.motion = ExportMotion::Animation;
  else if (motion == "test_sine") o.motion = ExportMotion::TestSine;
  else r.fail("motion", "'" + motion + "': expected \"animation\" or \"test_sine\"");
  const std::string buffer = r.string("buffer", "embedded");
  if (buffer == "external") o.external_bin = true;
  else if (buffer != "embedded") r.fail("buffer", "'" + buffer + "': expected \"embedded\" or \"external\"");
  const long long start = r.integer("points_start_number", 1);
  if (start < 0 || start > 1'000'000'000) r.fail("points_start_number", "must be in [0, 1000000000]");
  o.points_start_number = static_cast<int>(start);
  r.finish();
  return o;
}

}  // namespace lp
