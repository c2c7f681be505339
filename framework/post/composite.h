#pragma once
// Compositing a scene's later layers onto the frame below them (framework/animate/animator.h).
// Both run in parallel over rows; each pixel's arithmetic is fixed, so results do not depend on
// the thread count.
#include <array>

#include "framework/image/image.h"
#include "framework/render/frame_renderer.h"

namespace lp {

// A layer of one colour, given by its alpha (1 channel): frame += alpha * (colour - frame).
void composite_alpha_over(Image& frame, const Image& alpha, const std::array<float, 3>& colour);

// A layer given premultiplied (4 channels: colour * alpha, alpha):
//   Over: frame = frame * (1 - alpha) + colour;   Add: frame = frame + colour (linear light
//   sums; only the 8- and 16-bit outputs clamp it, EXR keeps it).
void composite_premultiplied(Image& frame, const Image& layer, Blend blend);

}  // namespace lp
