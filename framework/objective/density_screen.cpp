// density's lift (density_state.h) kept up to date: where a change moves the residual's sign, the
// sign's change blurred back is added, so the lift stays what build_lift() makes of the new state,
// in exact integers (the blur is linear).
#include <algorithm>
#include <cstdint>
#include <vector>

#include "framework/objective/density.h"
#include "framework/objective/density_state.h"

namespace lp {

void DensityObjective::update_lift(DensityState& st, DensityScratch& s, const Footprint& grown) const {
  const int r = static_cast<int>(taps_.size() / 2);
  const int gw = grown.x1 - grown.x0, gh = grown.y1 - grown.y0;
  const int x0 = std::max(0, grown.x0 - r), x1 = std::min(width_, grown.x1 + r), ow = x1 - x0;
  s.sign_rows.assign(static_cast<std::size_t>(ow) * gh, 0);
  for (int row = 0; row < gh; ++row) {
    const std::int8_t* in = s.sign_change.data() + static_cast<std::size_t>(row) * gw;
    std::int32_t* out = s.sign_rows.data() + static_cast<std::size_t>(row) * ow;
    for (int i = 0; i < gw; ++i) {
      if (in[i] == 0) continue;
      const int x = grown.x0 + i, lo = std::max(x0, x - r), hi = std::min(x1, x + r + 1);
      for (int o = lo; o < hi; ++o) out[o - x0] += in[i] * taps_[static_cast<std::size_t>(o - x + r)];
    }
  }
  const int y0 = std::max(0, grown.y0 - r), y1 = std::min(height_, grown.y1 + r);
  for (int t = y0; t < y1; ++t) {
    std::int32_t* lift = st.lift.data() + static_cast<std::size_t>(t) * width_ + x0;
    const int lo = std::max(grown.y0, t - r), hi = std::min(grown.y1, t + r + 1);
    for (int y = lo; y < hi; ++y) {
      const std::int32_t k = taps_[static_cast<std::size_t>(y - t + r)];
      const std::int32_t* in = s.sign_rows.data() + static_cast<std::size_t>(y - grown.y0) * ow;
      for (int o = 0; o < ow; ++o) lift[o] += k * in[o];
    }
  }
}

}  // namespace lp
