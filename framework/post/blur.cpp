// The blur's public class and the order of its passes for one frame (blur_plan.h describes the
// passes; blur_rows.cpp and blur_columns.cpp hold them, blur_plan.cpp the plans and buffers).
#include "framework/post/blur.h"

#include <stdexcept>
#include <vector>

#include "framework/post/blur_plan.h"

namespace lp {

using namespace blur_detail;

// Distinct channels (the first of each set of equal ones) paired in order; one left over is real.
std::vector<SoftShadowBlur::Impl::Unit> SoftShadowBlur::Impl::units_for(const std::vector<int>& distinct) {
  std::vector<Unit> units;
  for (std::size_t i = 0; i < distinct.size(); i += 2)
    units.push_back(i + 1 < distinct.size() ? Unit{distinct[i], distinct[i + 1]} : Unit{distinct[i], -1});
  return units;
}

template <int CH>
void SoftShadowBlur::Impl::apply_n(Image& frame) {
  // Grey frames (the paper's light masks are black shapes on white) have equal channels: blur
  // one and write it to all of them. The units depend on which channels are equal, found in
  // pass 1; it first assumes the last frame's, and runs again in the rare frame where that
  // was wrong, so the result depends on this frame alone.
  if (layout.empty()) {
    std::vector<int> all(CH);
    for (int c = 0; c < CH; ++c) all[static_cast<std::size_t>(c)] = c;
    layout = units_for(all);
  }
  reserve_work(layout);
  const unsigned differ = forward_rows<CH>(frame, layout, true);
  std::vector<int> distinct;
  int first[CH];
  for (int c = 0; c < CH; ++c) {
    first[c] = c;
    for (int d : distinct)
      if (!(differ >> (d * 4 + c) & 1u)) {
        first[c] = d;
        break;
      }
    if (first[c] == c) distinct.push_back(c);
  }
  const std::vector<Unit> units = units_for(distinct);
  if (units != layout) {
    layout = units;
    reserve_work(layout);
    forward_rows<CH>(frame, layout, false);
  }
  columns_pass(layout);
  inverse_rows<CH>(frame, layout, first);
}

void SoftShadowBlur::Impl::apply(Image& frame) {
  switch (channels) {
    case 1:
      apply_n<1>(frame);
      break;
    case 2:
      apply_n<2>(frame);
      break;
    case 3:
      apply_n<3>(frame);
      break;
    default:
      apply_n<4>(frame);
      break;
  }
}

SoftShadowBlur::SoftShadowBlur(int width, int height, int channels, const Image& kernel, BorderRule border)
    : impl_(std::make_unique<Impl>()) {
  if (width <= 0 || height <= 0 || channels < 1 || channels > Impl::kMaxChannels)
    throw std::invalid_argument("SoftShadowBlur: bad frame size or channel count");
  if (kernel.channels != 1 || kernel.width < 1 || kernel.height < 1 || kernel.width > width || kernel.height > height ||
      kernel.data.size() != kernel.pixel_count())
    throw std::invalid_argument("SoftShadowBlur: the kernel must be 1-channel and no larger than the frame");
  Impl& m = *impl_;
  m.width = width;
  m.height = height;
  m.channels = channels;
  m.border = border;
  m.kw = kernel.width;
  m.kh = kernel.height;
  m.cx = kernel.width / 2;
  m.cy = kernel.height / 2;
  if (m.kw == 1 && m.kh == 1 && kernel.data[0] == 1.0f) {
    m.identity = true;
    return;
  }
  // The kept pixel x reads padded pixels x + pad_x - (kw - 1 - cx) ... x + pad_x + cx; both ends
  // must stay inside [0, nx) without wrapping, for every x in the frame.
  m.pad_x = m.kw - 1 - m.cx;
  m.pad_y = m.kh - 1 - m.cy;
  m.nx = fft_friendly_size(width + m.kw - 1, true);
  m.ny = fft_friendly_size(height + m.kh - 1);
  m.columns[0] = m.nx / 2 + 1;
  m.columns[1] = m.nx;
  for (int shape = 0; shape < 2; ++shape) {
    int p = static_cast<int>(round_up(static_cast<std::size_t>(m.columns[shape]), 8));
    if ((p & (p - 1)) == 0) p += 8;
    m.pitch[shape] = p;
    m.blocks[shape] = (m.columns[shape] + Impl::kBlock - 1) / Impl::kBlock;
  }
  m.line_stride = round_up(static_cast<std::size_t>(m.nx), 16);
  m.make_plans();
  // Point symmetry about the centre (odd sizes only: an even side has no centre pixel) makes
  // the spectrum real; its imaginary parts are then rounding noise, and dropped.
  m.real_kernel = m.kw % 2 == 1 && m.kh % 2 == 1;
  for (int ky = 0; ky < m.kh && m.real_kernel; ++ky)
    for (int kx = 0; kx < m.kw && m.real_kernel; ++kx)
      m.real_kernel = kernel.at(kx, ky) == kernel.at(m.kw - 1 - kx, m.kh - 1 - ky);
  m.kernel_spectrum(kernel);
  m.make_constant_rows();
}

SoftShadowBlur::SoftShadowBlur(const BlurOptions& options, int width, int height, int channels)
    : SoftShadowBlur(width, height, channels, make_blur_kernel(options, width, height), options.border) {}

SoftShadowBlur::~SoftShadowBlur() = default;
SoftShadowBlur::SoftShadowBlur(SoftShadowBlur&&) noexcept = default;
SoftShadowBlur& SoftShadowBlur::operator=(SoftShadowBlur&&) noexcept = default;

void SoftShadowBlur::apply(Image& frame) {
  const Impl& m = *impl_;
  if (frame.width != m.width || frame.height != m.height || frame.channels != m.channels ||
      frame.data.size() != frame.pixel_count() * static_cast<std::size_t>(frame.channels))
    throw std::invalid_argument("SoftShadowBlur::apply: the frame's size differs from the one planned for");
  if (m.identity) return;
  impl_->apply(frame);
}

bool SoftShadowBlur::is_identity() const { return impl_->identity; }
int SoftShadowBlur::padded_width() const { return impl_->nx; }
int SoftShadowBlur::padded_height() const { return impl_->ny; }

}  // namespace lp
