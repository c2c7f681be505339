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
#include <vector>

#include "framework/objective/coverage_kernels.h"
#include "framework/objective/density.h"
#include "framework/objective/density_kernels.h"
#include "framework/objective/density_state.h"

namespace lp {

namespace {

constexpr int kMaxSweeps = 6;
constexpr double kWorkCap = 1.0e9;  // window pixels over all sweeps

// Floyd-Steinberg on `target` (kDensityUnit units) into `mask`, serpentine rows; each error
// split into sevenths ... sixteenths with the remainder kept, so the diffusion is exact.
void diffuse(const std::vector<std::int32_t>& target, int width, int height, std::vector<std::uint8_t>& mask) {
  const std::int64_t unit = kDensityUnit;
  std::vector<std::int64_t> cur(static_cast<std::size_t>(width) + 2, 0), next(cur.size(), 0);
  mask.assign(static_cast<std::size_t>(width) * height, 0);
  for (int y = 0; y < height; ++y) {
    const bool ltr = y % 2 == 0;
    const int dir = ltr ? 1 : -1;
    for (int i = 0; i < width; ++i) {
      const int x = ltr ? i : width - 1 - i;
      const std::size_t p = static_cast<std::size_t>(y) * width + x;
      const std::int64_t v = target[p] + cur[static_cast<std::size_t>(x) + 1];
      const bool lit = 2 * v > unit;
      mask[p] = lit;
      const std::int64_t e = v - (lit ? unit : 0);
      const std::int64_t a = e * 7 / 16, b = e * 3 / 16, c = e * 5 / 16, d = e - a - b - c;
      cur[static_cast<std::size_t>(x + dir) + 1] += a;
      next[static_cast<std::size_t>(x - dir) + 1] += b;
      next[static_cast<std::size_t>(x) + 1] += c;
      next[static_cast<std::size_t>(x + dir) + 1] += d;
    }
    cur.swap(next);
    std::fill(next.begin(), next.end(), 0);
  }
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
  bool crisp;
};

}  // namespace

std::int64_t DensityObjective::search_halftone(DensityScratch& s) const {
  const int r = static_cast<int>(taps_.size() / 2), win = 2 * r + 1, w = width_, h = height_;
  const std::size_t n = static_cast<std::size_t>(w) * h;
  diffuse(target_, w, h, s.mask);
  blur_mask(s);
  std::int64_t sum = blurred_sum(s);
  s.blurred.resize(n + coverage::kSpanPad);  // score_block()'s slack
  const std::vector<std::int32_t> plus = flip_kernel(taps_, 1), minus = flip_kernel(taps_, -1);
  const auto unit = static_cast<std::int32_t>(kDensityUnit);
  // Flipping pixel (x, y): its window, and its change at q there (the taps' product, or at a
  // crisp q the flip itself, q = p, or nothing).
  auto flip_at = [&](int x, int y) {
    const int sign = s.mask[static_cast<std::size_t>(y) * w + x] ? -1 : 1;
    const Footprint box{std::max(0, x - r), std::max(0, y - r), std::min(w, x + r + 1), std::min(h, y + r + 1)};
    const std::int32_t* k =
        (sign > 0 ? plus : minus).data() + static_cast<std::size_t>(box.y0 - y + r) * win + (box.x0 - x + r);
    return Flip{box, k, sign, any_crisp(box)};
  };
  auto change = [&](const Flip& f, int x, int y, int qx, int qy) {
    const std::int32_t kq = f.k[static_cast<std::ptrdiff_t>(qy - f.box.y0) * win + (qx - f.box.x0)];
    if (!f.crisp || !crisp_[static_cast<std::size_t>(qy) * w + qx]) return kq;
    return qx == x && qy == y ? f.sign * unit : 0;
  };
  std::int64_t* counted = nullptr;  // the current sweep's window count
  auto gain_of = [&](int x, int y) {
    ++*counted;
    const Flip f = flip_at(x, y);
    const std::size_t at = static_cast<std::size_t>(f.box.y0) * w + f.box.x0;
    if (!f.crisp)
      return density_kernels::score_block(target_.data() + at, s.blurred.data() + at, w, f.k, win, f.box.x1 - f.box.x0,
                                          f.box.y1 - f.box.y0);
    std::int64_t gain = 0;
    for (int qy = f.box.y0; qy < f.box.y1; ++qy)
      for (int qx = f.box.x0; qx < f.box.x1; ++qx) {
        const std::size_t q = static_cast<std::size_t>(qy) * w + qx;
        const std::int64_t e = std::int64_t{target_[q]} - s.blurred[q];
        gain += std::llabs(e - change(f, x, y, qx, qy)) - std::llabs(e);
      }
    return gain;
  };
  auto apply = [&](int x, int y) {  // exact integers: applying it twice restores everything
    ++*counted;
    const Flip f = flip_at(x, y);
    for (int qy = f.box.y0; qy < f.box.y1; ++qy)
      for (int qx = f.box.x0; qx < f.box.x1; ++qx)
        s.blurred[static_cast<std::size_t>(qy) * w + qx] += change(f, x, y, qx, qy);
    s.mask[static_cast<std::size_t>(y) * w + x] = f.sign > 0;
  };
  // A sweep: each pixel flipped if that lowers the sum; else a lit one moved to a dark neighbour (of 8)
  // if that does (greedy flips alone stall where light must move, not appear or vanish).
  double work = 0.0, last_sweep = 3.0 * static_cast<double>(n) * win * win;  // windows' pixels; a first guess
  constexpr int dx[8] = {1, 0, -1, 0, 1, -1, 1, -1}, dy[8] = {0, 1, 0, -1, 1, 1, -1, -1};
  for (int sweep = 0; sweep < kMaxSweeps && work + last_sweep <= kWorkCap; ++sweep) {
    std::int64_t moves = 0, windows = 0;
    counted = &windows;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const std::int64_t g = gain_of(x, y);
        if (g < 0) {
          apply(x, y), sum += g, ++moves;
          continue;
        }
        if (!s.mask[static_cast<std::size_t>(y) * w + x]) continue;
        apply(x, y);  // dark now: try lighting a neighbour instead
        bool moved = false;
        for (int i = 0; i < 8 && !moved; ++i) {
          const int qx = x + dx[i], qy = y + dy[i];
          if (qx < 0 || qy < 0 || qx >= w || qy >= h || s.mask[static_cast<std::size_t>(qy) * w + qx]) continue;
          const std::int64_t g2 = gain_of(qx, qy);
          if (g + g2 < 0) apply(qx, qy), sum += g + g2, ++moves, moved = true;
        }
        if (!moved) apply(x, y);
      }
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
