#include "framework/animate/animation_options.h"

#include <cmath>

#include "framework/core/error.h"
#include "framework/core/option_collector.h"

namespace lp {

int AnimationOptions::group_count(std::size_t instances) const {
  if (groups > 0) return groups;
  return std::max(1, static_cast<int>(std::lround(std::sqrt(static_cast<double>(instances) / 4.0))));
}

std::array<double, 3> read_axis_triple(const Json& v, const OptionAt& at) {
  std::array<double, 3> out{};
  if (v.is_number()) {
    out.fill(read_finite(v, at.source(), at.pointer()));
  } else if (v.is_array() && v.size() == 3) {
    for (int k = 0; k < 3; ++k) out[k] = read_finite(v[k], at.source(), pointer_join(at.pointer(), k));
  } else {
    at.fail("must be a number or [x, y, z] in degrees");
  }
  for (int k = 0; k < 3; ++k)
    if (out[k] < 0.0) at.fail("must be >= 0 on every axis (degrees)");
  return out;
}

namespace {

// A frequency must stay below the Nyquist rate of the block's fps; the default ones too.
void check_frequency(ObjectReader& r, const char* part, const OscillatorOptions& o, double fps) {
  if (o.frequency > 0.0 && o.frequency < fps / 2.0) return;
  if (!r.has(part)) r.fail("fps", std::string("is too low for the default ") + part + " frequency");
  ObjectReader(r.json()[part], r.source(), r.pointer(part))
      .fail("frequency", "must be > 0 and below fps / 2 = " + quote_number(fps / 2.0) + " (natural frequency, Hz)");
}

}  // namespace

AnimationOptions parse_animation_options(const Json* block, const std::string& source, std::uint64_t seed) {
  AnimationOptions o;
  o.seed = seed;
  if (!block) return o;
  if (!block->is_object()) fail_input(source, "/animation = " + json_excerpt(*block) + ": must be an object");
  OptionReader r(*block, source, "/animation");
  o.describe(r);
  check_frequency(r.reader(), "group", o.group.oscillator, o.fps);
  check_frequency(r.reader(), "instance", o.instance.oscillator, o.fps);
  if (o.loop && r.has("samples"))
    r.reader().fail("samples",
                    "is the excitation length of a motion that does not loop; a looping one (/animation/loop, "
                    "true by default) is as long as the sequence: add \"loop\": false");
  r.finish();
  return o;
}

std::vector<SectionSpec> animation_sections() {
  return collect_sections<AnimationOptions>(
      {.id = "animation",
       .pointer = "/animation",
       .title = "Motion",
       .help =
           "How the pattern sways (paper section 4.2): 1/f^beta excitations drive damped oscillators per group and per "
           "instance. Magnitudes and ranges are pixels and degrees of the render."});
}

}  // namespace lp
