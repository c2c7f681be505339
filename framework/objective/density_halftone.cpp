// density's quality reference (density.h, halftone_z()): no lower bound is known for a blurred
// objective over binary renders, so z is read against the best binary image lightplan's own
// search finds at the pixel level, "z_ht". Any pattern is a binary image, so z / z_ht < 1 is
// possible; it says how close the shapes come to what free pixels reach.
//
// The search: Floyd-Steinberg error diffusion of the target (serpentine, in integers), then
// sweeps in raster order flipping each pixel whose flip lowers the sum, or else moving a lit
// pixel to a dark neighbour if that does, scored exactly as a change is (a flip moves the blurred
// render by the taps' outer product over its window). All integers and one fixed order, so the
// same guide and sigma give the same bits everywhere. Its cost is capped by work counted, not
// time (a time cap would make the value depend on the machine): sweeps stop when one changes
// nothing, after kMaxSweeps, or before one that, at the last one's cost, would pass kWorkCap
// window pixels; so a large render gets fewer sweeps, a huge one error diffusion alone.
#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <utility>
#include <vector>

#include "framework/image/error_diffusion.h"
#include "framework/objective/coverage_kernels.h"
#include "framework/objective/density.h"
#include "framework/objective/density_kernels.h"
#include "framework/objective/density_state.h"

namespace lp {

namespace {

constexpr int kMaxSweeps = 6;
constexpr double kWorkCap = 1.0e9;  // window pixels over all sweeps

// Floyd-Steinberg on `target` (kDensityUnit units) into `mask`, serpentine rows, in exact integers.
void diffuse(const std::vector<std::int32_t>& target, int width, int height, std::vector<std::uint8_t>& mask) {
  const std::int64_t unit = kDensityUnit;
  mask.assign(static_cast<std::size_t>(width) * height, 0);
  serpentine_diffuse<std::int64_t>(
      width, height, [&](std::size_t p) { return target[p]; },
      [&](std::size_t p, std::int64_t v) {
        const bool lit = 2 * v > unit;
        mask[p] = lit;
        return lit ? unit : 0;
      });
}

// A flip's blurred change over its window, sign x the taps' outer product, with score_block()'s
// slack after it.
std::vector<std::int32_t> flip_kernel(const std::vector<std::int32_t>& taps, int sign) {
  const std::size_t win = taps.size();
  std::vector<std::int32_t> k(win * win + 4, 0);
  for (std::size_t i = 0; i < win; ++i)
    for (std::size_t j = 0; j < win; ++j) k[i * win + j] = sign * taps[i] * taps[j];
  return k;
}

// Flipping one pixel: its window (clipped to the frame), its kernel there, and whether the window
// holds a crisp pixel.
struct Flip {
  Footprint box;
  const std::int32_t* k;
  int sign;
  bool crisp, all_crisp;  // all: the flip changes its own pixel alone
};

// The greedy sweeps over s.mask and s.blurred, one pixel at a time in raster order.
class HalftoneSweeper {
 public:
  // window_crisp: per pixel, 0 if its window holds no crisp pixel, 2 if only crisp ones, else 1.
  HalftoneSweeper(const std::vector<std::int32_t>& target, const std::vector<std::uint8_t>& crisp,
                  std::vector<std::uint8_t> window_crisp, const std::vector<std::int32_t>& taps, int w, int h,
                  DensityScratch& s)
      : target_(target), crisp_(crisp), window_crisp_(std::move(window_crisp)), plus_(flip_kernel(taps, 1)),
        minus_(flip_kernel(taps, -1)), r_(static_cast<int>(taps.size() / 2)), win_(2 * r_ + 1), w_(w), h_(h), s_(s) {}

  // One sweep: each pixel flipped if that lowers the sum; else a lit one moved to a dark neighbour
  // (of 8) if that does (greedy flips alone stall where light must move, not appear or vanish).
  // Adds the gains to `sum`; returns the moves made and the windows counted.
  std::pair<std::int64_t, std::int64_t> sweep(std::int64_t& sum) {
    std::int64_t moves = 0;
    const std::int64_t windows = windows_;
    for (int y = 0; y < h_; ++y)
      for (int x = 0; x < w_; ++x) moves += visit(x, y, sum);
    return {moves, windows_ - windows};
  }

 private:
  static constexpr int dx_[8] = {1, 0, -1, 0, 1, -1, 1, -1}, dy_[8] = {0, 1, 0, -1, 1, 1, -1, -1};

  bool visit(int x, int y, std::int64_t& sum) {
    const std::int64_t g = gain_of(x, y);
    if (g < 0) return apply(x, y), sum += g, true;
    if (!s_.mask[static_cast<std::size_t>(y) * w_ + x]) return false;
    apply(x, y);  // dark now: try lighting a neighbour instead
    for (int i = 0; i < 8; ++i) {
      const int qx = x + dx_[i], qy = y + dy_[i];
      if (qx < 0 || qy < 0 || qx >= w_ || qy >= h_ || s_.mask[static_cast<std::size_t>(qy) * w_ + qx]) continue;
      const std::int64_t g2 = gain_of(qx, qy);
      if (g + g2 < 0) return apply(qx, qy), sum += g + g2, true;
    }
    apply(x, y);
    return false;
  }
  // Flipping pixel (x, y): its window, and its change at q there (the taps' product, or at a
  // crisp q the flip itself, q = p, or nothing).
  Flip flip_at(int x, int y) const {
    const int sign = s_.mask[static_cast<std::size_t>(y) * w_ + x] ? -1 : 1;
    const Footprint box{std::max(0, x - r_), std::max(0, y - r_), std::min(w_, x + r_ + 1), std::min(h_, y + r_ + 1)};
    const std::int32_t* k =
        (sign > 0 ? plus_ : minus_).data() + static_cast<std::size_t>(box.y0 - y + r_) * win_ + (box.x0 - x + r_);
    const std::uint8_t c = window_crisp_[static_cast<std::size_t>(y) * w_ + x];
    return Flip{box, k, sign, c != 0, c == 2};
  }
  std::int32_t change(const Flip& f, int x, int y, int qx, int qy) const {
    const std::int32_t kq = f.k[static_cast<std::ptrdiff_t>(qy - f.box.y0) * win_ + (qx - f.box.x0)];
    if (!f.crisp || !crisp_[static_cast<std::size_t>(qy) * w_ + qx]) return kq;
    return qx == x && qy == y ? f.sign * static_cast<std::int32_t>(kDensityUnit) : 0;
  }
  std::int64_t gain_of(int x, int y) {
    ++windows_;
    const Flip f = flip_at(x, y);
    if (f.all_crisp) {  // most of a black-and-white drawing (the bundled strokes: 83% of its pixels crisp)
      const std::size_t p = static_cast<std::size_t>(y) * w_ + x;
      const std::int64_t e = std::int64_t{target_[p]} - s_.blurred[p];
      return std::llabs(e - f.sign * kDensityUnit) - std::llabs(e);
    }
    const std::size_t at = static_cast<std::size_t>(f.box.y0) * w_ + f.box.x0;
    if (!f.crisp)
      return density_kernels::score_block(target_.data() + at, s_.blurred.data() + at, w_, f.k, win_,
                                          f.box.x1 - f.box.x0, f.box.y1 - f.box.y0);
    std::int64_t gain = 0;
    for (int qy = f.box.y0; qy < f.box.y1; ++qy)
      for (int qx = f.box.x0; qx < f.box.x1; ++qx) {
        const std::size_t q = static_cast<std::size_t>(qy) * w_ + qx;
        const std::int64_t e = std::int64_t{target_[q]} - s_.blurred[q];
        gain += std::llabs(e - change(f, x, y, qx, qy)) - std::llabs(e);
      }
    return gain;
  }
  void apply(int x, int y) {  // exact integers: applying it twice restores everything
    ++windows_;
    const Flip f = flip_at(x, y);
    s_.mask[static_cast<std::size_t>(y) * w_ + x] = f.sign > 0;
    if (f.all_crisp) {
      s_.blurred[static_cast<std::size_t>(y) * w_ + x] += f.sign * static_cast<std::int32_t>(kDensityUnit);
      return;
    }
    if (!f.crisp) {  // the kernel alone: rows of plain adds, which the compiler vectorizes
      for (int qy = f.box.y0; qy < f.box.y1; ++qy) {
        std::int32_t* b = s_.blurred.data() + static_cast<std::size_t>(qy) * w_ + f.box.x0;
        const std::int32_t* k = f.k + static_cast<std::ptrdiff_t>(qy - f.box.y0) * win_;
        for (int i = 0; i < f.box.x1 - f.box.x0; ++i) b[i] += k[i];
      }
      return;
    }
    for (int qy = f.box.y0; qy < f.box.y1; ++qy)
      for (int qx = f.box.x0; qx < f.box.x1; ++qx)
        s_.blurred[static_cast<std::size_t>(qy) * w_ + qx] += change(f, x, y, qx, qy);
  }

  const std::vector<std::int32_t>& target_;
  const std::vector<std::uint8_t>& crisp_;
  std::vector<std::uint8_t> window_crisp_;
  std::vector<std::int32_t> plus_, minus_;
  int r_, win_, w_, h_;
  DensityScratch& s_;
  std::int64_t windows_ = 0;
};

}  // namespace

std::int64_t DensityObjective::search_halftone(DensityScratch& s) const {
  const int r = static_cast<int>(taps_.size() / 2), win = 2 * r + 1, w = width_, h = height_;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  diffuse(target_, w, h, s.mask);
  blur_mask(s);
  std::int64_t sum = blurred_sum(s);
  s.blurred.resize(n + coverage::kSpanPad);  // score_block()'s slack
  std::vector<std::uint8_t> window_crisp(n, 0);
  if (!crisp_.empty())
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const Footprint box{std::max(0, x - r), std::max(0, y - r), std::min(w, x + r + 1), std::min(h, y + r + 1)};
        const std::int64_t c = crisp_count(box);
        window_crisp[static_cast<std::size_t>(y) * w + x] = c == 0 ? 0
                                                            : c == std::int64_t{box.x1 - box.x0} * (box.y1 - box.y0)
                                                                ? 2
                                                                : 1;
      }
  HalftoneSweeper sweeper(target_, crisp_, std::move(window_crisp), taps_, w, h, s);
  double work = 0.0, last_sweep = 3.0 * static_cast<double>(n) * win * win;  // windows' pixels; a first guess
  for (int sweep = 0; sweep < kMaxSweeps && work + last_sweep <= kWorkCap; ++sweep) {
    const auto [moves, windows] = sweeper.sweep(sum);
    last_sweep = static_cast<double>(windows) * win * win;
    work += last_sweep;
    if (moves == 0) break;
  }
  s.blurred.resize(n);
  return sum;
}

std::vector<std::uint8_t> DensityObjective::halftone() const {
  DensityScratch s;
  search_halftone(s);
  return s.mask;
}

double DensityObjective::halftone_z() const {
  std::call_once(halftone_->once, [&] {
    DensityScratch s;
    halftone_->z = z_of(search_halftone(s));
  });
  return halftone_->z;
}

}  // namespace lp
