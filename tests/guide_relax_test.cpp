// The guide start's relaxation (guide_relax.h): its centres spread as blue noise (the nearest
// neighbour of each no closer than a share of the hexagonal spacing its density asks for, where
// the diffused centres, jittered in their cells, come much closer), its coverage of a ramp band by
// band within 0.05 of the grey, the bright half included, and the same bits from the same input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "framework/objective/mean_abs_difference.h"
#include "framework/render/shape_loader.h"
#include "strategies/local_search/guide_start.h"
#include "tests/support/strategy_run.h"

namespace lp {
namespace {

ShapeSet relax_test_shapes() { return load_shapes({"builtin:triangle", "builtin:square", "builtin:circle"}); }

Image relax_test_flat(int w, int h, float g) {
  Image out(w, h, 1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) out.at(x, y) = g;
  return out;
}

Image relax_test_ramp(int w, int h) {
  Image out(w, h, 1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) out.at(x, y) = static_cast<float>((x + 0.5) / w);
  return out;
}

GuideStartSettings relax_test_settings(bool relaxed) {
  GuideStartSettings s{4.5, 100000, {}};
  s.relax.scale_min = 3.0;
  s.relax.scale_max = 12.0;
  if (!relaxed) s.relax.sweeps = 0, s.relax.fit_passes = -1;
  return s;
}

// The smallest distance between two centres more than `margin` pixels inside the frame (by brute
// force: every pair), so the frame's edges, where cells are clipped, do not decide it.
double min_centre_spacing(const Pattern& p, double margin) {
  double best = std::numeric_limits<double>::infinity();
  auto inside = [&](const Instance& in) {
    return in.x > margin && in.y > margin && in.x < p.width - margin && in.y < p.height - margin;
  };
  for (std::size_t i = 0; i < p.instances.size(); ++i)
    for (std::size_t j = i + 1; j < p.instances.size(); ++j) {
      const Instance &a = p.instances[i], &b = p.instances[j];
      if (inside(a) && inside(b)) best = std::min(best, std::hypot(a.x - b.x, a.y - b.y));
    }
  return best;
}

TEST(GuideStart, RelaxedCentresKeepAMinimumSpacingTheDiffusedOnesDoNot) {
  const int w = 160, h = 120;
  const ShapeSet shapes = relax_test_shapes();
  const Image guide = relax_test_flat(w, h, 0.3f);
  const Pattern frame = test::empty_frame(w, h);
  const Pattern diffused = guide_start(frame, guide, shapes, relax_test_settings(false), 4);
  const Pattern relaxed = guide_start(frame, guide, shapes, relax_test_settings(true), 4);
  ASSERT_EQ(relaxed.instances.size(), diffused.instances.size());  // the relaxation moves, never adds
  // Centres of a hexagonal lattice of this density lie d apart: n d^2 sqrt(3) / 2 = w h.
  const double d = std::sqrt(2.0 * w * h / (std::sqrt(3.0) * static_cast<double>(relaxed.instances.size())));
  const double spaced = min_centre_spacing(relaxed, 8.0), jittered = min_centre_spacing(diffused, 8.0);
  EXPECT_GT(spaced, 0.5 * d) << "hexagonal spacing " << d;
  EXPECT_LT(jittered, 0.25 * d) << "hexagonal spacing " << d;
}

TEST(GuideStart, RelaxedCoverageOfARampFollowsItsGreyInEveryBand) {
  const int w = 256, h = 96, bands = 16;
  const ShapeSet shapes = relax_test_shapes();
  const Pattern p = guide_start(test::empty_frame(w, h), relax_test_ramp(w, h), shapes, relax_test_settings(true), 3);
  RasterScratch scratch;
  const std::vector<std::uint8_t> mask = render_mask(p, shapes, scratch);
  for (int b = 0; b < bands; ++b) {
    const int x0 = b * w / bands, x1 = (b + 1) * w / bands;
    std::int64_t lit = 0;
    for (int y = 0; y < h; ++y)
      for (int x = x0; x < x1; ++x) lit += mask[static_cast<std::size_t>(y) * w + x] != 0;
    const double grey = (x0 + x1) / 2.0 / w;  // the band's mean of (x + 0.5) / w
    EXPECT_NEAR(static_cast<double>(lit) / ((x1 - x0) * h), grey, 0.05) << "band " << b;
  }
  for (const Instance& in : p.instances) {
    ASSERT_GE(in.scale, 3.0);
    ASSERT_LE(in.scale, 12.0);
  }
}

TEST(GuideStart, RelaxedStartIsTheSameBitsForTheSameSeed) {
  const ShapeSet shapes = relax_test_shapes();
  const Image guide = relax_test_ramp(128, 64);
  const Pattern a = guide_start(test::empty_frame(128, 64), guide, shapes, relax_test_settings(true), 5),
                b = guide_start(test::empty_frame(128, 64), guide, shapes, relax_test_settings(true), 5);
  EXPECT_TRUE(test::same_pattern(a, b));
}

}  // namespace
}  // namespace lp
