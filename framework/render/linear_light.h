#pragma once
// Frames are rendered in linear light: coverage is an area average of light, a soft shadow a
// convolution of it and added light a sum of it, and each is right only on linear values. The
// colours of patterns and styles are sRGB display values (configs, pattern files); these give
// their linear-light versions, the renderer's input for frames (framework/image/colour.h).
#include "framework/pattern/pattern.h"
#include "framework/render/frame_renderer.h"

namespace lp {

// Every instance's colour through the sRGB EOTF.
void to_linear_light(Pattern& pattern);
// The background and foreground through the sRGB EOTF.
FrameStyle to_linear_light(FrameStyle style);

}  // namespace lp
