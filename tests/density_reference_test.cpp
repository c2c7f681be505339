// density's quality reference, z_ht (density_halftone.cpp): the z of a binary image, so never
// below the best binary render, and close to it; checked against every binary render of tiny
// guides (4x4: 2^16 of them); and the search, which skips pixels whose surroundings did not change,
// finds the same image as visiting every pixel in every sweep, written plainly here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <utility>
#include <cstdint>
#include <vector>

#include "framework/objective/density.h"
#include "framework/objective/mean_abs_difference.h"
#include "tests/support/random_pattern.h"

namespace lp {
namespace {

// The lowest z over all 2^(w h) binary renders.
double brute_force_best(const DensityObjective& o) {
  const int n = o.width() * o.height();
  std::vector<std::uint8_t> mask(static_cast<std::size_t>(n));
  double best = INFINITY;
  for (std::uint32_t bits = 0; bits < (1u << n); ++bits) {
    for (int i = 0; i < n; ++i) mask[static_cast<std::size_t>(i)] = (bits >> i) & 1u;
    best = std::min(best, o.evaluate_mask(mask));
  }
  return best;
}

struct Case {
  double sigma;
  DensityObjective::Edges edges;
};

TEST(DensityReference, HalftoneIsNeverBelowTheBestBinaryRenderAndCloseToIt) {
  double worst_ratio = 0.0;
  int exact = 0, cases = 0;
  for (const Case c : {Case{0.5, DensityObjective::Edges::Blurred}, Case{1.0, DensityObjective::Edges::Blurred},
                       Case{0.5, DensityObjective::Edges::Crisp}})
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      Image g = test::random_guide(4, 4, seed);
      if (c.edges == DensityObjective::Edges::Crisp)  // its left half black and white: some pixels crisp
        for (int y = 0; y < 4; ++y)
          for (int x = 0; x < 2; ++x) g.data[static_cast<std::size_t>(y) * 4 + x] = (x + y) % 2 ? 1.0f : 0.0f;
      const DensityObjective o(g, test::builtin_shapes(),
                               DensityObjective::Options{.sigma = c.sigma, .edges = c.edges});
      const double best = brute_force_best(o), ht = o.halftone_z();
      SCOPED_TRACE("sigma " + std::to_string(c.sigma) + " seed " + std::to_string(seed));
      EXPECT_GE(ht, best);                           // it is a binary render's z
      EXPECT_EQ(ht, o.evaluate_mask(o.halftone()));  // and that render's, bit for bit
      // Where the blur's window (2r + 1 = 7 at sigma 1) spans the 4x4 frame, every pixel interacts
      // with every other and local moves stall further from the optimum (measured: at most 1.40x).
      EXPECT_LE(ht, (c.sigma < 1.0 ? 1.15 : 1.5) * best + 1e-4);
      const QualityReference ref = o.quality_reference();
      EXPECT_EQ(ref.value, ht);
      EXPECT_EQ(ref.label, "z_ht");
      EXPECT_FALSE(ref.proven);
      worst_ratio = std::max(worst_ratio, best > 0 ? ht / best : 1.0);
      exact += ht == best;
      ++cases;
    }
  // What the search reaches on these guides (printed: a regression shows as a change here).
  std::printf("halftone: %d of %d at the optimum, worst z_ht / best %.4f\n", exact, cases, worst_ratio);
}

// density_halftone.cpp's search as first written: Floyd-Steinberg in serpentine rows (exact integer
// shares), then up to 6 sweeps visiting every pixel, flipping it if that lowers the sum, else moving a
// lit one to the first dark neighbour (of 8) for which that does; every window summed in plain loops.
std::vector<std::uint8_t> plain_halftone(const DensityObjective& o) {
  const int w = o.width(), h = o.height(), r = static_cast<int>(o.taps().size() / 2);
  const auto& t = o.target();
  const auto& taps = o.taps();
  const std::int64_t unit = std::int64_t{1} << 24;
  auto crisp = [&](int x, int y) { return !o.crisp().empty() && o.crisp()[static_cast<std::size_t>(y * w + x)]; };
  std::vector<std::uint8_t> m(static_cast<std::size_t>(w * h), 0);
  std::vector<std::int64_t> err(static_cast<std::size_t>(w * h), 0);
  for (int y = 0; y < h; ++y)
    for (int i = 0; i < w; ++i) {
      const int dir = y % 2 == 0 ? 1 : -1, x = dir > 0 ? i : w - 1 - i;
      const std::int64_t v = t[static_cast<std::size_t>(y * w + x)] + err[static_cast<std::size_t>(y * w + x)];
      m[static_cast<std::size_t>(y * w + x)] = 2 * v > unit;
      const std::int64_t e = v - (2 * v > unit ? unit : 0);
      const std::int64_t a = e * 7 / 16, b = e * 3 / 16, c = e * 5 / 16, d = e - a - b - c;
      auto add = [&](int qx, int qy, std::int64_t part) {
        if (qx >= 0 && qx < w && qy < h) err[static_cast<std::size_t>(qy * w + qx)] += part;
      };
      add(x + dir, y, a), add(x - dir, y + 1, b), add(x, y + 1, c), add(x + dir, y + 1, d);
    }
  auto blurred_at = [&](int x, int y) {
    if (crisp(x, y)) return m[static_cast<std::size_t>(y * w + x)] ? unit : 0;
    std::int64_t b = 0;
    for (int j = -r; j <= r; ++j)
      for (int i = -r; i <= r; ++i)
        if (x + i >= 0 && x + i < w && y + j >= 0 && y + j < h && m[static_cast<std::size_t>((y + j) * w + x + i)])
          b += std::int64_t{taps[static_cast<std::size_t>(i + r)]} * taps[static_cast<std::size_t>(j + r)];
    return b;
  };
  // What flipping the pixels in `px` does to the sum over their windows.
  auto gain = [&](std::initializer_list<std::pair<int, int>> px) {
    std::int64_t before = 0, after = 0;
    std::vector<std::pair<int, int>> q;
    for (auto [x, y] : px)
      for (int j = std::max(0, y - r); j < std::min(h, y + r + 1); ++j)
        for (int i = std::max(0, x - r); i < std::min(w, x + r + 1); ++i)
          if (std::find(q.begin(), q.end(), std::pair{i, j}) == q.end()) q.emplace_back(i, j);
    for (auto [i, j] : q) before += std::llabs(t[static_cast<std::size_t>(j * w + i)] - blurred_at(i, j));
    for (auto [x, y] : px) m[static_cast<std::size_t>(y * w + x)] ^= 1;
    for (auto [i, j] : q) after += std::llabs(t[static_cast<std::size_t>(j * w + i)] - blurred_at(i, j));
    for (auto [x, y] : px) m[static_cast<std::size_t>(y * w + x)] ^= 1;
    return after - before;
  };
  constexpr int dx[8] = {1, 0, -1, 0, 1, -1, 1, -1}, dy[8] = {0, 1, 0, -1, 1, 1, -1, -1};
  for (int sweep = 0, moves = 1; sweep < 6 && moves > 0; ++sweep) {
    moves = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        if (gain({{x, y}}) < 0) {
          m[static_cast<std::size_t>(y * w + x)] ^= 1, ++moves;
          continue;
        }
        if (!m[static_cast<std::size_t>(y * w + x)]) continue;
        for (int k = 0; k < 8; ++k) {
          const int qx = x + dx[k], qy = y + dy[k];
          if (qx < 0 || qy < 0 || qx >= w || qy >= h || m[static_cast<std::size_t>(qy * w + qx)]) continue;
          if (gain({{x, y}, {qx, qy}}) < 0) {
            m[static_cast<std::size_t>(y * w + x)] = 0, m[static_cast<std::size_t>(qy * w + qx)] = 1, ++moves;
            break;
          }
        }
      }
  }
  return m;
}

TEST(DensityReference, TheSearchFindsWhatVisitingEveryPixelFinds) {
  // A smooth grey with noise, its left quarter black and white (crisp pixels), wide enough that a
  // sweep skips most of the frame.
  for (const double sigma : {0.6, 1.0}) {
    const std::uint64_t seed = sigma < 1.0 ? 1 : 2;
    Image g = test::random_guide(64, 32, seed);
    for (int y = 0; y < g.height; ++y)
      for (int x = 0; x < g.width; ++x)
        g.at(x, y) = x < 16 ? ((x / 5 + y / 5) % 2 ? 1.0f : 0.0f) : 0.15f + 0.6f * x / 64.0f + 0.1f * g.at(x, y);
    const DensityObjective o(g, test::builtin_shapes(), DensityObjective::Options{.sigma = sigma});
    ASSERT_FALSE(o.crisp().empty());
    SCOPED_TRACE(testing::Message() << "sigma " << sigma << " seed " << seed);
    const std::vector<std::uint8_t> want = plain_halftone(o);
    EXPECT_EQ(o.halftone(), want);
    EXPECT_EQ(o.halftone_z(), o.evaluate_mask(want));
  }
}

TEST(DensityReference, MaskScoreIsEvaluateOfAPatternThatRendersIt) {
  const Image g = test::random_guide(24, 16, 3);
  const DensityObjective o(g, test::builtin_shapes(), 2.0);
  Pattern empty;
  empty.width = 24, empty.height = 16;
  EXPECT_EQ(o.evaluate_mask(std::vector<std::uint8_t>(24 * 16, 0)), o.evaluate(empty));
}

TEST(DensityReference, MeanAbsReportsItsProvenBound) {
  const Image g = test::random_guide(8, 8, 2);
  const MeanAbsDifference m(g, test::builtin_shapes());
  const QualityReference ref = m.quality_reference();
  EXPECT_EQ(ref.value, m.lower_bound());
  EXPECT_EQ(ref.label, "z_LB");
  EXPECT_TRUE(ref.proven);
}

}  // namespace
}  // namespace lp
