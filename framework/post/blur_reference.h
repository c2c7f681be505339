#pragma once
// Direct spatial convolution with the same kernel centre (w/2, h/2) and border rules as
// SoftShadowBlur, accumulated in double: the reference the FFT blur is tested and timed against.
#include "framework/image/image.h"
#include "framework/post/blur.h"

namespace lp {

Image convolve_direct(const Image& frame, const Image& kernel, BorderRule border = {});

}  // namespace lp
