#pragma once
// Internal to framework/image: fitting a native-size guide to the render size.
#include <string>

#include "framework/image/guide.h"
#include "framework/image/image.h"

namespace lp::detail {

// Under Refuse, fails naming both sizes unless a w x h guide fits the render size to within
// half a pixel; called before decoding so a refused guide costs only its header.
void check_aspect(int w, int h, int width, int height, AspectPolicy policy, const std::string& name);

// Resamples a 1-channel guide to width x height under `policy`; `name` is for messages. An
// image already of that size is returned unchanged (bit-exact).
Image fit_guide(Image native, int width, int height, AspectPolicy policy, const std::string& name);

// Filtered resize of a 1-channel image (lanczos3 when shrinking, blackman-harris otherwise),
// clamped to [0, 1] because both filters have negative lobes.
Image resize_grey(const Image& src, int width, int height);

}  // namespace lp::detail
