#include "framework/animate/animation_options.h"

#include <cmath>

#include "framework/core/error.h"

namespace lp {

int AnimationOptions::group_count(std::size_t instances) const {
  if (groups > 0) return groups;
  return std::max(1, static_cast<int>(std::lround(std::sqrt(static_cast<double>(instances) / 4.0))));
}

namespace {

double non_negative(ObjectReader& r, const std::string& key, double fallback, const std::string& unit) {
  const double v = r.number(key, fallback);
  if (!(v >= 0.0)) r.fail(key, "must be >= 0 (" + unit + ")");
  return v;
}

// One number for all three axes or [x, y, z], each >= 0.
std::array<double, 3> triple(ObjectReader& r, const std::string& key, std::array<double, 3> fallback) {
  const Json* v = r.find(key);
  if (!v) return fallback;
  std::array<double, 3> out{};
  if (v->is_number()) {
    out.fill(read_finite(*v, r.source(), r.pointer(key)));
  } else if (v->is_array() && v->size() == 3) {
    for (int k = 0; k < 3; ++k) out[k] = read_finite((*v)[k], r.source(), pointer_join(r.pointer(key), k));
  } else {
    r.fail(key, "must be a number or [x, y, z] in degrees");
  }
  for (int k = 0; k < 3; ++k)
    if (out[k] < 0.0) r.fail(key, "must be >= 0 on every axis (degrees)");
  return out;
}

OscillatorOptions oscillator(ObjectReader& r, OscillatorOptions o, double fps) {
  o.beta = r.number("beta", o.beta);
  if (!(o.beta >= 0.0 && o.beta <= 4.0)) r.fail("beta", "must be in [0, 4]");
  o.frequency = r.number("frequency", o.frequency);
  if (!(o.frequency > 0.0 && o.frequency < fps / 2.0))
    r.fail("frequency", "must be > 0 and below fps / 2 = " + quote_number(fps / 2.0) + " (natural frequency, Hz)");
  o.damping = r.number("damping", o.damping);
  if (!(o.damping > 0.0 && o.damping < 1.0)) r.fail("damping", "must be in (0, 1) (damping ratio of an underdamped oscillator)");
  return o;
}

}  // namespace

AnimationOptions parse_animation_options(const Json* block, const std::string& source, std::uint64_t seed) {
  AnimationOptions o;
  o.seed = seed;
  if (!block) return o;
  if (!block->is_object()) fail_input(source, "/animation = " + json_excerpt(*block) + ": must be an object");
  ObjectReader r(*block, source, "/animation");
  o.fps = r.number("fps", o.fps);
  if (!(o.fps > 0.0 && o.fps <= 1000.0)) r.fail("fps", "must be > 0 and <= 1000 (frames per second)");
  const long long n = r.integer("samples", o.samples);
  if (n < 4 || n > 1'000'000) r.fail("samples", "must be in [4, 1000000] (excitation length, frames)");
  o.samples = static_cast<int>(n);
  o.deviation = r.number("deviation", o.deviation);
  if (!(o.deviation >= 0.0 && o.deviation <= 1.0)) r.fail("deviation", "must be in [0, 1]");
  o.seed = r.unsigned_integer("seed", seed);
  if (const Json* g = r.find("groups")) {
    if (g->is_string() && g->get<std::string>() == "auto") {
      o.groups = 0;
    } else if (g->is_number_integer() && g->get<long long>() >= 1 && g->get<long long>() <= 10000) {
      o.groups = static_cast<int>(g->get<long long>());
    } else {
      r.fail("groups", "must be \"auto\" or an integer in [1, 10000]");
    }
  }
  o.fuzzifier = r.number("fuzzifier", o.fuzzifier);
  if (!(o.fuzzifier > 1.0 && o.fuzzifier <= 10.0)) r.fail("fuzzifier", "must be in (1, 10]");
  o.wind_angle = r.number("wind_angle", o.wind_angle);
  const long long pool = r.integer("signal_pool", o.signal_pool);
  if (pool < 1 || pool > 1'000'000) r.fail("signal_pool", "must be in [1, 1000000]");
  o.signal_pool = static_cast<int>(pool);

  if (r.has("group")) {
    const Json& gj = *r.find("group");
    if (!gj.is_object()) r.fail("group", "must be an object");
    ObjectReader g(gj, source, r.pointer("group"));
    o.group.oscillator = oscillator(g, o.group.oscillator, o.fps);
    o.group.major = non_negative(g, "major", o.group.major, "pixels");
    o.group.minor = non_negative(g, "minor", o.group.minor, "pixels");
    o.group.range = non_negative(g, "range", o.group.range, "pixels");
    g.finish();
  } else {
    // The defaults must still respect this block's fps.
    if (!(o.group.oscillator.frequency < o.fps / 2.0)) r.fail("fps", "is too low for the default group frequency");
  }
  if (r.has("instance")) {
    const Json& ij = *r.find("instance");
    if (!ij.is_object()) r.fail("instance", "must be an object");
    ObjectReader in(ij, source, r.pointer("instance"));
    o.instance.oscillator = oscillator(in, o.instance.oscillator, o.fps);
    o.instance.offset = non_negative(in, "offset", o.instance.offset, "pixels");
    o.instance.rotation = triple(in, "rotation", o.instance.rotation);
    o.instance.offset_range = non_negative(in, "offset_range", o.instance.offset_range, "pixels");
    o.instance.rotation_range = triple(in, "rotation_range", o.instance.rotation_range);
    in.finish();
  } else if (!(o.instance.oscillator.frequency < o.fps / 2.0)) {
    r.fail("fps", "is too low for the default instance frequency");
  }
  r.finish();
  return o;
}

}  // namespace lp
