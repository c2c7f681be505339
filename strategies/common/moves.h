#pragma once
// Moves the stochastic strategies share: a new random instance, the small perturbation the paper
// applies to every instance of every candidate, and the random starting pattern. Each takes its
// numbers from the caller's Stream in a fixed order, so a strategy stays deterministic and the
// cell heuristic's runs are unchanged by the move to this file.
#include <cstdint>

#include "framework/core/rng.h"
#include "framework/pattern/pattern.h"

namespace lp {

// Where new instances come from: scale uniform in [scale_min, scale_max], rotations about x and y
// uniform in [-tilt_max, tilt_max], about z uniform in [-180, 180), shape uniform.
struct NewInstanceRange {
  double scale_min = 8.0, scale_max = 40.0, tilt_max = 30.0;
};

// The per-candidate jitter of an instance (normal, sigmas in pixels and degrees).
struct Perturbation {
  double offset_sigma = 1.0, rotation_sigma = 3.0, tilt_sigma = 1.0, tilt_max = 30.0;
  double probability = 1.0;  // chance an instance is perturbed at all (the paper: every one)
};

double wrap_degrees(double a);  // into [-180, 180) for |a| < 540

// A new instance centred in [x0, x1) x [y0, y1).
Instance random_instance(Stream& rng, const NewInstanceRange& range, int shape_count, double x0, double y0, double x1,
                         double y1);

// Jitters centre (clamped to the frame), rotation about z (wrapped) and tilts (clamped).
void perturb_instance(Instance& in, Stream& rng, const Perturbation& p, double width, double height);

// `count` random instances over the whole frame, from Stream(seed, 0, 0, Purpose::InitialPattern).
Pattern random_start(const Pattern& frame, int count, const NewInstanceRange& range, int shape_count,
                     std::uint64_t seed);

}  // namespace lp
