#pragma once
// The motion's groups found before optimization, from the guide's light alone (fuzzy C-means of
// pixel positions weighted by G), so that no instance's group depends on the other instances:
// stored with the pattern (Pattern::groups), an instance's group is drawn from its membership of
// these centres at its own centre (framework/animate/motion.h).
#include "framework/animate/animation_options.h"
#include "framework/image/image.h"
#include "framework/pattern/pattern.h"

namespace lp {

// Pixels per instance the group count's "auto" assumes: round(sqrt(L / 4)) groups, L the guide's
// light in patches of this many pixels (sum of G / 576), the animate rule of round(sqrt(n / 4))
// with each patch of light standing for an instance (the instances are not known yet).
inline constexpr double kLightPerGroupUnit = 24.0 * 24.0;
// At most this many pixels fit the centres (a regular grid over the guide; the stride doubles
// until it fits): the fit stays a few milliseconds at any render size.
inline constexpr std::size_t kGuideGroupPoints = 4096;

// `options.groups` (or auto, above), `options.fuzzifier` and `options.seed` (k-means++ draws);
// a guide without light gives one group at its centre. Deterministic, serial: the same bits on
// any thread count.
MotionGroups guide_groups(const Image& guide, const AnimationOptions& options);

}  // namespace lp
