#include "framework/animate/in_motion_objective.h"

// in_motion's quality reference, z_est (in_motion_objective.h): the base's reference plus the
// drift its groups' sway adds (motion_drift_estimate.h).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "framework/animate/fuzzy_cmeans.h"
#include "framework/animate/motion_drift_estimate.h"
#include "framework/objective/density.h"
#include "framework/objective/guide_units.h"
#include "framework/objective/mean_abs_difference.h"

namespace lp {

QualityReference InMotionObjective::quality_reference() const {
  std::call_once(estimate_once_, [&] { estimate_ = drift_estimate(); });
  return estimate_;
}

QualityReference InMotionObjective::drift_estimate() const {
  const QualityReference base = base_->quality_reference();
  QualityReference est{std::numeric_limits<double>::quiet_NaN(), "z_est", false, "an estimate, not a bound"};
  std::vector<std::uint8_t> all_blurred;  // density without crisp pixels
  DriftTarget target{width(), height()};
  if (const auto* m = dynamic_cast<const MeanAbsDifference*>(base_.get())) {
    target.values = &m->guide_units();
    target.unit = kGuideUnit;
  } else if (const auto* d = dynamic_cast<const DensityObjective*>(base_.get())) {
    target.values = &d->target();
    target.unit = static_cast<double>(kDensityUnit);
    if (d->crisp().empty()) all_blurred.assign(static_cast<std::size_t>(width()) * height(), 0);
    target.binary = d->crisp().empty() ? &all_blurred : &d->crisp();
  }
  if (!std::isfinite(base.value) || !target.values || groups_.centres.empty()) return est;
  // Each group's offset in each sampled frame, to whole pixels; and no motion, for the still.
  std::vector<std::vector<std::array<int, 2>>> shifts(groups_.centres.size()), still(groups_.centres.size());
  for (std::size_t g = 0; g < shifts.size(); ++g)
    for (long long t : times_) {
      const auto o = motion_.group_offset(static_cast<int>(g), t);
      shifts[g].push_back({static_cast<int>(std::lrint(o[0])), static_cast<int>(std::lrint(o[1]))});
      still[g].push_back({0, 0});
    }
  // A pixel moves with its likeliest group (the paper draws an instance's from its memberships),
  // found once for both passes.
  std::vector<int> likeliest(static_cast<std::size_t>(width()) * height());
  std::vector<double> row;
  for (int y = 0; y < height(); ++y)
    for (int x = 0; x < width(); ++x) {
      fcm_memberships({x + 0.5, y + 0.5}, groups_.centres, groups_.fuzzifier, row);
      likeliest[static_cast<std::size_t>(y) * width() + x] =
          static_cast<int>(std::max_element(row.begin(), row.end()) - row.begin());
    }
  const auto group_of = [&](int x, int y) { return likeliest[static_cast<std::size_t>(y) * width() + x]; };
  const double moving = motion_drift_cost(target, group_of, shifts);
  const double resting = motion_drift_cost(target, group_of, still);
  // At rest the pattern pays no drift: the weight w scores it (1 - w) of the frames' drift.
  est.value = base.value + (1.0 - rest_weight_) * (moving - resting);
  char kind[96] = "an estimate, not a bound; no bound is proven";
  if (std::isfinite(lower_bound()))
    std::snprintf(kind, sizeof kind, "an estimate, not a bound; proven: z_LB = %.6f", lower_bound());
  est.kind = kind;
  return est;
}

}  // namespace lp
