#pragma once
// The options of the moves the stochastic strategies share (cell_heuristic, random_search, and
// simulated_annealing through either): the random starting pattern, the instance cap, the scale
// range and step, and the per-candidate perturbation. One reader and one validate(), so every
// strategy takes the same keys with the same defaults and rejects a bad value with the same
// message. Each strategy's Options derives from it, so its fields read as the strategy's own.
#include <string>

#include "framework/core/json_reader.h"
#include "strategies/common/moves.h"

namespace lp {

struct MoveOptions {
  int initial_count = 20;   // instances of the random starting pattern
  int max_instances = 5000;  // no creation beyond this many instances
  double scale_min = 8.0, scale_max = 40.0;  // a new instance's scale, and the clamp for all scales
  double scale_step = 0.1;                   // relative size of a grow/shrink step
  double offset_sigma = 1.0, rotation_sigma = 3.0, tilt_sigma = 1.0;  // perturbation (pixels, degrees)
  double tilt_max = 30.0;                    // rotations about x and y stay within [-tilt_max, tilt_max]
  double perturb_probability = 1.0;          // chance an instance is perturbed in a candidate

  NewInstanceRange range() const { return {scale_min, scale_max, tilt_max}; }
  Perturbation perturbation() const { return {offset_sigma, rotation_sigma, tilt_sigma, tilt_max, perturb_probability}; }

  // Reads these keys from `r` (the strategy's block), keeping the defaults for absent ones.
  void read(ObjectReader& r);
  // InputError naming the field: "<source>: <pointer>/tilt_max = 90: must be in [0, 90)".
  void validate(const std::string& source, const std::string& pointer) const;
};

}  // namespace lp
