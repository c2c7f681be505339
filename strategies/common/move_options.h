#pragma once
// The options of the moves the stochastic strategies share (cell_heuristic, random_search, and
// simulated_annealing through either): the random starting pattern, the instance cap, the scale
// range and step, and the per-candidate perturbation. One describe() and one validate(), so every
// strategy takes the same keys with the same defaults and rejects a bad value with the same
// message. Each strategy's Options derives from it, so its fields read as the strategy's own.
#include <string>

#include "framework/core/option_spec.h"
#include "strategies/common/moves.h"

namespace lp {

struct MoveOptions {
  int initial_count = 20;
  int max_instances = 5000;
  double scale_min = 8.0, scale_max = 40.0;
  double scale_step = 0.1;
  double offset_sigma = 1.0, rotation_sigma = 3.0, tilt_sigma = 1.0;
  double tilt_max = 30.0;
  double perturb_probability = 1.0;

  NewInstanceRange range() const { return {scale_min, scale_max, tilt_max}; }
  Perturbation perturbation() const {
    return {offset_sigma, rotation_sigma, tilt_sigma, tilt_max, perturb_probability};
  }

  template <class V>
  void describe(V& v) {
    v.integer("initial_count", initial_count, Range{0, 1'000'000}, "instances of the random starting pattern");
    v.integer("max_instances", max_instances, Range{1, 1'000'000}, "no creation beyond this many instances");
    v.number("scale_min", scale_min, above(0), "smallest scale of a new instance, and the clamp for all scales",
             {.unit = "pixels"});
    v.number("scale_max", scale_max, any_value(), "largest scale of a new instance, and the clamp; >= scale_min",
             {.unit = "pixels"});
    v.number("scale_step", scale_step, closed_open(0, 1), "relative size of a grow/shrink step");
    v.number("offset_sigma", offset_sigma, at_least(0), "per-candidate perturbation of every centre (normal)",
             {.unit = "pixels"});
    v.number("rotation_sigma", rotation_sigma, at_least(0), "... of every rotation about z (normal)",
             {.unit = "degrees"});
    v.number("tilt_sigma", tilt_sigma, at_least(0), "... of every rotation about x and y (normal)",
             {.unit = "degrees"});
    v.number("tilt_max", tilt_max, closed_open(0, 90),
             "rotations about x and y stay within [-tilt_max, tilt_max]; new instances draw them there (0: flat)",
             {.unit = "degrees"});
    v.number("perturb_probability", perturb_probability, Range{0, 1},
             "chance that an instance is perturbed in a candidate");
  }
  // The rules between keys: "<source>: <pointer>/scale_max = 5: must be >= scale_min (8)".
  void validate(const std::string& source, const std::string& pointer) const;
};

}  // namespace lp
