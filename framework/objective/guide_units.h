#pragma once
// The guide in integer units. mean_abs scores in units of 1/65535 of full light: an 8-bit or
// 16-bit guide is represented exactly (v / 255 = 257 v / 65535), and every sum over pixels is an
// integer sum, so the value of a pattern does not depend on the order its pixels are added in.
// That is what makes an incremental score equal a full evaluation bit for bit, and several
// changes accepted together equal the same changes applied one by one. A float guide (EXR, or
// one resampled to the render size) is rounded to the nearest unit: z moves by at most 1/131070
// (half a unit) from the value the float guide would give.
#include <cmath>
#include <cstdint>

namespace lp {

inline constexpr std::int32_t kGuideUnit = 65535;

// Values outside [0, 1] (an EXR guide may hold them) and NaN are clamped: z stays in [0, 1].
inline std::int32_t to_guide_units(float g) {
  if (!(g > 0.0f)) return 0;
  if (g >= 1.0f) return kGuideUnit;
  return static_cast<std::int32_t>(std::lrint(static_cast<double>(g) * kGuideUnit));
}

}  // namespace lp
