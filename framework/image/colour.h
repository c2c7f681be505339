#pragma once
// The sRGB transfer functions (IEC 61966-2-1) between display values, which configs, pattern
// files, PNG, TIFF and MP4 hold, and linear light, which frames are rendered, blurred and
// composited in and EXR holds (docs/animation.md, "Colour"). The primaries are sRGB's, which are
// BT.709's, throughout: only the transfer differs.
#include <array>
#include <cstdint>

namespace lp {

// What an image's numbers mean.
enum class ColourSpace {
  Srgb,    // sRGB-encoded display values in [0, 1]
  Linear,  // linear light, sRGB / BT.709 primaries, unbounded above (added light can exceed 1)
};

// The EOTF: a display value (clamped to [0, 1]) to linear light.
float srgb_to_linear(float display);
std::array<float, 3> srgb_to_linear(const std::array<float, 3>& display);
// The inverse: linear light (clamped to [0, 1], white being the brightest display value) to a
// display value.
float linear_to_srgb(float linear);
// round(255 * linear_to_srgb(linear)) by table, for the per-pixel loops of 8-bit outputs. NaN
// gives 0.
std::uint8_t linear_to_srgb8(float linear);

}  // namespace lp
