#include "framework/render/linear_light.h"

#include "framework/image/colour.h"

namespace lp {

void to_linear_light(Pattern& pattern) {
  for (Instance& in : pattern.instances) in.color = srgb_to_linear(in.color);
}

FrameStyle to_linear_light(FrameStyle style) {
  style.background = srgb_to_linear(style.background);
  style.foreground = srgb_to_linear(style.foreground);
  return style;
}

}  // namespace lp
