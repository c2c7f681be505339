#include "app/cli/common_options.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "framework/core/error.h"
#include "framework/core/json_reader.h"

namespace lp::cli {

void add_guide_options(Args& args) {
  args.option("channel", "C", "where the guide's grey value comes from: luminance, red, green, blue, alpha",
              "luminance");
  args.flag("invert", "use 1 - V as the guide's grey value");
  args.option("aspect", "P", "a guide of another aspect ratio than the render: refuse, stretch, crop, pad", "refuse");
  args.option("max-image-side", "N", "refuse images larger than N pixels on a side", "16384");
}

GuideOptions read_guide_options(const Args& args) {
  GuideOptions o;
  o.channel = parse_guide_channel(args.get("channel", "luminance"), "--channel");
  o.invert = args.flag_set("invert");
  o.aspect = parse_aspect_policy(args.get("aspect", "refuse"), "--aspect");
  const long long cap = args.get_int("max-image-side", 16384);
  if (cap < 1 || cap > 1 << 20) fail_input("--max-image-side", std::to_string(cap) + ": must be in [1, 1048576]");
  o.max_side = static_cast<int>(cap);
  return o;
}

std::uint64_t parse_seed(const std::string& text, const std::string& flag) {
  errno = 0;
  char* end = nullptr;
  const unsigned long long v = std::strtoull(text.c_str(), &end, 10);
  if (text.empty() || !std::isdigit(static_cast<unsigned char>(text[0])) || *end != '\0' || errno == ERANGE)
    fail_input(flag, "'" + text + "': must be an integer in [0, " + std::to_string(UINT64_MAX) + "]");
  return v;
}

std::array<float, 3> parse_color(const std::string& text, const std::string& flag) {
  std::array<float, 3> c{};
  if (text.size() == 7 && text[0] == '#') {
    for (int k = 0; k < 3; ++k) {
      char* end = nullptr;
      const std::string hex = text.substr(1 + 2 * k, 2);
      const long v = std::strtol(hex.c_str(), &end, 16);
      if (*end != '\0') fail_input(flag, "'" + text + "' is not a colour (expected r,g,b in [0, 1] or #rrggbb)");
      c[k] = static_cast<float>(v) / 255.0f;
    }
    return c;
  }
  std::stringstream ss(text);
  std::string part;
  int k = 0;
  while (std::getline(ss, part, ',')) {
    char* end = nullptr;
    const double v = std::strtod(part.c_str(), &end);
    if (k >= 3 || part.empty() || *end != '\0' || !std::isfinite(v) || v < 0.0 || v > 1.0)
      fail_input(flag, "'" + text + "' is not a colour (expected r,g,b in [0, 1] or #rrggbb)");
    c[k++] = static_cast<float>(v);
  }
  if (k != 3) fail_input(flag, "'" + text + "' is not a colour (expected r,g,b in [0, 1] or #rrggbb)");
  return c;
}

}  // namespace lp::cli
