#include "framework/image/guide_resample.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include "framework/core/error.h"
#include "framework/image/image_input.h"

namespace lp::detail {

namespace {

std::string size_text(int w, int h) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%dx%d (aspect %.3f)", w, h, double(w) / double(h));
  return buf;
}

// Same aspect, to within half a pixel at the render size in either dimension.
bool same_aspect(int w, int h, int W, int H) {
  const double h_at_W = double(h) * W / w;
  const double w_at_H = double(w) * H / h;
  return std::abs(h_at_W - H) <= 0.5 && std::abs(w_at_H - W) <= 0.5;
}

Image resize_or_keep(Image src, int w, int h) {
  if (src.width == w && src.height == h) return src;
  return resize_grey(src, w, h);
}

}  // namespace

void check_aspect(int w, int h, int width, int height, AspectPolicy policy, const std::string& name) {
  if (policy != AspectPolicy::Refuse || same_aspect(w, h, width, height)) return;
  fail_input(name, "is " + size_text(w, h) + " but the render size is " + size_text(width, height) +
                       "; set the guide's \"aspect\" to \"stretch\", \"crop\" or \"pad\", or change the render size");
}

Image resize_grey(const Image& src, int width, int height) {
  // OIIO wraps our buffers; nothing is copied and the input is not written.
  OIIO::ImageBuf in(OIIO::ImageSpec(src.width, src.height, 1, OIIO::TypeFloat), const_cast<float*>(src.data.data()));
  Image out(width, height, 1);
  OIIO::ImageBuf dst(OIIO::ImageSpec(width, height, 1, OIIO::TypeFloat), out.data.data());
  const bool shrinking = width <= src.width && height <= src.height;
  if (!OIIO::ImageBufAlgo::resize(dst, in, shrinking ? "lanczos3" : "blackman-harris", 0.0f, dst.roi())) {
    throw std::runtime_error("resizing the guide failed: " + one_line(dst.geterror()));
  }
  for (float& v : out.data) v = std::isnan(v) ? 0.0f : std::clamp(v, 0.0f, 1.0f);
  return out;
}

Image fit_guide(Image native, int width, int height, AspectPolicy policy, const std::string& name) {
  if (width <= 0 || height <= 0) throw std::invalid_argument("fit_guide: render size must be positive");
  const int w = native.width, h = native.height;
  if (w == width && h == height) return native;
  if (same_aspect(w, h, width, height) || policy == AspectPolicy::Stretch) return resize_grey(native, width, height);

  check_aspect(w, h, width, height, policy, name);
  switch (policy) {
    case AspectPolicy::Refuse:
      break;  // unreachable: check_aspect refused it
    case AspectPolicy::Crop: {
      const double s = std::max(double(width) / w, double(height) / h);
      // One side matches exactly; the other is at least the render size.
      const int sw = std::max(width, int(std::lround(w * s)));
      const int sh = std::max(height, int(std::lround(h * s)));
      const Image scaled = resize_or_keep(std::move(native), sw, sh);
      Image out(width, height, 1);
      const int ox = (sw - width) / 2, oy = (sh - height) / 2;
      for (int y = 0; y < height; ++y) std::copy_n(scaled.row(y + oy) + ox, width, out.row(y));
      return out;
    }
    case AspectPolicy::Pad: {
      const double s = std::min(double(width) / w, double(height) / h);
      const int sw = std::clamp(int(std::lround(w * s)), 1, width);
      const int sh = std::clamp(int(std::lround(h * s)), 1, height);
      const Image scaled = resize_or_keep(std::move(native), sw, sh);
      Image out(width, height, 1, 0.0f);
      const int ox = (width - sw) / 2, oy = (height - sh) / 2;
      for (int y = 0; y < sh; ++y) std::copy_n(scaled.row(y), sw, out.row(y + oy) + ox);
      return out;
    }
    case AspectPolicy::Stretch:
      break;
  }
  return resize_grey(native, width, height);
}

}  // namespace lp::detail
