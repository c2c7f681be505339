// density's quality reference, z_ht (density_halftone.cpp): the z of a binary image, so never
// below the best binary render, and close to it; checked against every binary render of tiny
// guides (4x4: 2^16 of them).
#include <gtest/gtest.h>

#include <cmath>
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
