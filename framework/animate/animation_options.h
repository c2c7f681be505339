#pragma once
// The config's "animation" block: how the pattern sways (paper section 4.2). Every key is
// optional; unknown keys are errors. Defaults give a gentle breeze; magnitudes and ranges are
// pixels, so scale them with the render size (the defaults suit 512 to 1080 pixels).
//
//   "animation": {
//     "fps": 30,              k: frames per second, of the motion and of the video
//     "loop": true,           the motion is periodic over the sequence: its last frame leads into
//                             its first as smoothly as any frame into the next (docs/animation.md)
//     "samples": 2000,        N: excitation length in frames when "loop" is false (longer
//                             animations repeat it; oscillators start at rest). A looping motion's
//                             excitation is as long as the sequence, so "samples" needs "loop": false
//     "deviation": 0.1,       m: sigma of each spectral amplitude as a fraction of its mean
//     "seed": <top-level seed>,
//     "groups": "auto",       or a count; auto = round(sqrt(instances / 4)), at least 1
//     "fuzzifier": 2,         fuzzy C-means m, > 1
//     "wind_angle": 0,        degrees: direction of the major group motion, from +x towards +y
//                             (image y points down, so positive angles turn clockwise on screen)
//     "signal_pool": 1024,    instances beyond this share excitations, each at its own time shift
//     "group": {              two oscillators per group, beta = 2 excitations
//       "beta": 2, "frequency": 0.25, "damping": 0.3,
//       "major": 12, "minor": 4,    magnitudes, pixels (along / across the wind)
//       "range": 16                 the group offset's length is clamped to this, pixels
//     },
//     "instance": {           five oscillators per instance, beta = 1 excitations
//       "beta": 1, "frequency": 0.8, "damping": 0.2,
//       "offset": 2,                magnitude of the two planar offsets, pixels
//       "rotation": [6, 6, 8],      magnitudes about x, y, z, degrees (or one number for all)
//       "offset_range": 4,          the instance offset's length is clamped to this, pixels
//       "rotation_range": [15, 15, 20]  each rotation offset is clamped to +-this, degrees
//     }
//   }
//
// Magnitudes are in output units: an excitation sample e in [-1, 1] drives its oscillator with
// the force w^2 * magnitude * e (unit mass, w = 2 pi frequency), so a slow excitation would
// hold the oscillator at magnitude * e pixels or degrees; faster content is filtered or, near
// the natural frequency, amplified by up to 1 / (2 damping); the ranges bound the result.
// frequency is the natural frequency in Hz and must be below the Nyquist rate fps / 2; damping
// is the damping ratio, in (0, 1) (underdamped, as the swaying look needs).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "framework/core/json_reader.h"
#include "framework/core/option_reader.h"

namespace lp {

struct OscillatorOptions {
  double beta = 1.0;
  double frequency = 0.8;  // Hz
  double damping = 0.2;    // ratio

  bool operator==(const OscillatorOptions&) const = default;

  // The frequency's bound depends on the block's fps: parse_animation_options checks it.
  template <class V>
  void describe(V& v) {
    v.number("beta", beta, Range{0, 4}, "spectral exponent of the 1/f^beta excitation");
    v.custom({.key = "frequency",
              .type = OptionType::Number,
              .default_value = frequency,
              .range = above(0),
              .unit = "Hz",
              .note = "below fps / 2",
              .help = "natural frequency"},
             [&](const Json&, const OptionAt& at) { frequency = at.reader.number(at.key, frequency); });
    v.number("damping", damping, open_range(0, 1), "damping ratio of an underdamped oscillator",
             {.note = "damping ratio of an underdamped oscillator"});
  }
};

// One number for all three axes or [x, y, z], each >= 0 (degrees).
std::array<double, 3> read_axis_triple(const Json& v, const OptionAt& at);

struct GroupMotionOptions {
  OscillatorOptions oscillator{2.0, 0.25, 0.3};
  double major = 12.0;  // pixels
  double minor = 4.0;   // pixels
  double range = 16.0;  // pixels

  bool operator==(const GroupMotionOptions&) const = default;

  template <class V>
  void describe(V& v) {
    oscillator.describe(v);
    v.number("major", major, at_least(0), "magnitude along the wind", {.unit = "pixels", .note = "pixels"});
    v.number("minor", minor, at_least(0), "magnitude across the wind", {.unit = "pixels", .note = "pixels"});
    v.number("range", range, at_least(0), "the group offset's length is clamped to this",
             {.unit = "pixels", .note = "pixels"});
  }
};

struct InstanceMotionOptions {
  OscillatorOptions oscillator{1.0, 0.8, 0.2};
  double offset = 2.0;                                     // pixels
  std::array<double, 3> rotation{6.0, 6.0, 8.0};           // degrees
  double offset_range = 4.0;                               // pixels
  std::array<double, 3> rotation_range{15.0, 15.0, 20.0};  // degrees

  bool operator==(const InstanceMotionOptions&) const = default;

  template <class V>
  void describe(V& v) {
    oscillator.describe(v);
    v.number("offset", offset, at_least(0), "magnitude of the two planar offsets",
             {.unit = "pixels", .note = "pixels"});
    v.custom({.key = "rotation",
              .type = OptionType::Array,
              .default_value = Json(rotation),
              .unit = "degrees",
              .help = "magnitudes about x, y, z, each >= 0 (or one number for all)"},
             [&](const Json& j, const OptionAt& at) { rotation = read_axis_triple(j, at); });
    v.number("offset_range", offset_range, at_least(0), "the instance offset's length is clamped to this",
             {.unit = "pixels", .note = "pixels"});
    v.custom({.key = "rotation_range",
              .type = OptionType::Array,
              .default_value = Json(rotation_range),
              .unit = "degrees",
              .help = "each rotation offset is clamped to +-this, each >= 0 (or one number for all)"},
             [&](const Json& j, const OptionAt& at) { rotation_range = read_axis_triple(j, at); });
  }
};

// The longest sequence a looping motion can be periodic over (its excitations are that long).
inline constexpr long long kMaxLoopFrames = 1'000'000;

struct AnimationOptions {
  double fps = 30.0;
  bool loop = true;
  int samples = 2000;
  double deviation = 0.1;
  std::uint64_t seed = 1;
  int groups = 0;  // 0: from the instance count
  double fuzzifier = 2.0;
  double wind_angle = 0.0;  // degrees
  int signal_pool = 1024;
  GroupMotionOptions group;
  InstanceMotionOptions instance;

  // Equal options make the same motion (animate warns where a config's differs from a run's).
  bool operator==(const AnimationOptions&) const = default;

  int group_count(std::size_t instances) const;

  template <class V>
  void describe(V& v) {
    v.number("fps", fps, open_closed(0, 1000), "k: frames per second, of the motion and of the video",
             {.unit = "frames/s", .refusal = "must be > 0 and <= 1000 (frames per second)"});
    v.boolean("loop", loop,
              "the motion is periodic over the sequence: its last frame leads into its first (docs/animation.md)");
    // Listed without a default: it only exists for a motion that does not loop (a looping one's
    // excitation is the sequence's length), so the listed defaults together are accepted.
    v.custom({.key = "samples",
              .type = OptionType::Integer,
              .default_value = Json(),
              .range = Range{4, 1'000'000},
              .unit = "frames",
              .help = "N: excitation length of a motion that does not loop; longer animations repeat it",
              .absent = "2000 with \"loop\": false; a looping motion's is the sequence's length"},
             [&](const Json&, const OptionAt& at) {
               const long long n = at.reader.integer(at.key, samples);
               if (n < 4 || n > 1'000'000) at.fail("must be in [4, 1000000] (excitation length, frames)");
               samples = static_cast<int>(n);
             });
    v.number("deviation", deviation, Range{0, 1}, "m: sigma of each spectral amplitude as a fraction of its mean");
    v.integer("seed", seed, at_least(0), "the motion's random streams",
              {.says_integer = false, .absent = "the config's seed"});
    v.custom({.key = "groups",
              .type = OptionType::Integer,
              .default_value = Json(),
              .range = Range{1, 10000},
              .help = "fuzzy C-means groups, or \"auto\"",
              .absent = "auto: round(sqrt(instances / 4)), at least 1"},
             [&](const Json& g, const OptionAt& at) {
               if (g.is_string() && g.get<std::string>() == "auto") groups = 0;
               else if (g.is_number_integer() && g.get<long long>() >= 1 && g.get<long long>() <= 10000)
                 groups = g.get<int>();
               else at.fail("must be \"auto\" or an integer in [1, 10000]");
             });
    v.number("fuzzifier", fuzzifier, open_closed(1, 10), "fuzzy C-means m");
    v.number("wind_angle", wind_angle, any_value(),
             "direction of the major group motion, from +x towards +y (clockwise on screen)", {.unit = "degrees"});
    v.integer("signal_pool", signal_pool, Range{1, 1'000'000},
              "instances beyond this share excitations, each at its own time shift", {.says_integer = false});
    v.object("group", group, "two oscillators per group, beta = 2 excitations", {.refusal = "must be an object"});
    v.object("instance", instance, "five oscillators per instance, beta = 1 excitations",
             {.refusal = "must be an object"});
  }
};

// Reads the "animation" block (`block` may be null: all defaults). `seed` is the config's
// top-level seed, used unless the block names its own. Every bad value is an InputError naming
// `source` and the JSON pointer.
AnimationOptions parse_animation_options(const Json* block, const std::string& source, std::uint64_t seed);

// The listing of the "animation" block and its "group" and "instance" objects.
std::vector<SectionSpec> animation_sections();

}  // namespace lp
