// density with crisp edges (the default's): where the guide is locally black and white the
// render is compared unblurred, elsewhere blurred; against brute force and by hand.
#include <gtest/gtest.h>

#include <cmath>

#include "framework/core/rng.h"
#include "framework/objective/density.h"
#include "framework/objective/density_state.h"
#include "framework/objective/guide_units.h"
#include "framework/objective/mean_abs_difference.h"
#include "framework/objective/objective_registry.h"
#include "framework/render/shape_loader.h"
#include "tests/support/random_change_run.h"
#include "tests/support/random_pattern.h"
#include "tests/support/test_shapes.h"

namespace lp {
namespace {

DensityObjective::Options crisp(double sigma) { return {.sigma = sigma, .edges = DensityObjective::Edges::Crisp}; }

std::vector<std::int32_t> units(const Image& g) {
  std::vector<std::int32_t> u(g.data.size());
  for (std::size_t i = 0; i < u.size(); ++i) u[i] = to_guide_units(g.data[i]);
  return u;
}

TEST(CrispPixels, ABinaryGuideIsCrispEverywhereAGreyOneNowhere) {
  const int w = 30, h = 20;
  Image binary(w, h, 1, 0.0f);
  for (int i = 0; i < w * h; i += 3) binary.data[static_cast<std::size_t>(i)] = 1.0f;
  const auto all = crisp_pixels(units(binary), w, h, 3);
  ASSERT_EQ(all.size(), static_cast<std::size_t>(w * h));
  for (auto c : all) EXPECT_EQ(c, 1);
  EXPECT_TRUE(crisp_pixels(units(Image(w, h, 1, 0.5f)), w, h, 3).empty());
  // 0.045 and 0.955 are not grey: scanner noise on a binary drawing keeps it crisp.
  EXPECT_EQ(crisp_pixels(units(Image(w, h, 1, 0.045f)), w, h, 3).size(), static_cast<std::size_t>(w * h));
  EXPECT_EQ(crisp_pixels(units(Image(w, h, 1, 0.955f)), w, h, 3).size(), static_cast<std::size_t>(w * h));
  // A dark or light grey an artist drew is grey: the foliage plan's strip (25 of 255), 0.06, 0.94.
  for (const float g : {25.0f / 255.0f, 0.06f, 0.94f})
    EXPECT_TRUE(crisp_pixels(units(Image(w, h, 1, g)), w, h, 3).empty()) << g;
}

TEST(CrispPixels, AHalfGreyFrameIsCrispWhereItsWindowHoldsLessThanHalfGrey) {
  // Columns 0-9 grey, 10-19 black; radius 2, so a window spans 5 columns (fewer at the frame's
  // edge). Column 10's window (8-12) holds 2 grey columns of 5: crisp. Column 9's (7-11): 3 of 5,
  // not crisp. Row 0's windows are cut by the frame but hold the same proportion.
  const int w = 20, h = 8;
  Image g(w, h, 1, 0.0f);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < 10; ++x) g.data[static_cast<std::size_t>(y) * w + x] = 0.5f;
  const auto c = crisp_pixels(units(g), w, h, 2);
  ASSERT_EQ(c.size(), static_cast<std::size_t>(w * h));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) EXPECT_EQ(c[static_cast<std::size_t>(y) * w + x], x >= 10 ? 1 : 0) << x << "," << y;
}

TEST(DensityCrisp, OnABinaryGuideEqualsMeanAbs) {
  const ShapeSet shapes = test::every_fill_path_shapes();
  Image g(48, 36, 1, 0.0f);
  for (int y = 8; y < 28; ++y)
    for (int x = 10; x < 40; ++x) g.data[static_cast<std::size_t>(y) * 48 + x] = 1.0f;
  const DensityObjective density(g, shapes, crisp(3.0));
  const MeanAbsDifference mean_abs(g, shapes);
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    const Pattern p = test::random_pattern(48, 36, 12, 3, 14, seed, true);
    EXPECT_DOUBLE_EQ(density.evaluate(p), mean_abs.evaluate(p)) << seed;  // both exact: G is 0 or 1
  }
  // The registry's density on such a guide is mean_abs's code under density's name.
  const auto made = make_objective(read_objective(Json::object(), "c.json", "/objective"), g, shapes);
  EXPECT_EQ(made->name(), "density");
  EXPECT_NE(dynamic_cast<const MeanAbsDifference*>(made.get()), nullptr);
  EXPECT_EQ(made->lower_bound(), mean_abs.lower_bound());
}

TEST(DensityCrisp, EqualsTheSumOfUnblurredAndBlurredTermsDoneByHand) {
  const ShapeSet shapes = test::every_fill_path_shapes();
  const int w = 50, h = 31;
  const Image g = test::half_grey_half_binary(w, h, 25, 7);
  const DensityObjective obj(g, shapes, crisp(1.5));
  const auto& c = obj.crisp();
  ASSERT_EQ(c.size(), static_cast<std::size_t>(w * h));
  const Pattern p = test::random_pattern(w, h, 15, 3, 12, 3, true);
  RasterScratch rs;
  const auto mask = render_mask(p, shapes, rs);
  // The objective's own taps, a 2D convolution written out, zero outside the frame.
  const int r = static_cast<int>(obj.taps().size() / 2);
  auto blur = [&](const std::vector<double>& img, int x, int y) {
    double s = 0;
    for (int j = -r; j <= r; ++j)
      for (int i = -r; i <= r; ++i) {
        const int xx = x + i, yy = y + j;
        if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
        s += obj.taps()[static_cast<std::size_t>(i + r)] / 4096.0 * obj.taps()[static_cast<std::size_t>(j + r)] /
             4096.0 * img[static_cast<std::size_t>(yy) * w + xx];
      }
    return s;
  };
  const std::vector<double> gd(g.data.begin(), g.data.end()), md(mask.begin(), mask.end());
  double z = 0;
  int crisp_count = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      crisp_count += c[i];
      z += c[i] ? std::fabs(gd[i] - md[i]) : std::fabs(blur(gd, x, y) - blur(md, x, y));
    }
  EXPECT_GT(crisp_count, w * h / 4);
  EXPECT_LT(crisp_count, w * h * 3 / 4);
  EXPECT_NEAR(obj.evaluate(p), z / (w * h), 2e-5);
}

// The shared differential run (its small moves overlap their old places, so they cross the
// edge between the halves now and then), with the blurred render and the tile sums compared too.
TEST(DensityCrisp, ChangesEqualFullEvaluationAcrossTheEdge) {
  const ShapeSet shapes = test::every_fill_path_shapes();
  for (std::uint64_t seq = 0; seq < 40; ++seq) {
    const int w = 40 + static_cast<int>(seq % 5) * 11, h = 30 + static_cast<int>(seq % 3) * 9;
    const DensityObjective obj(test::half_grey_half_binary(w, h, w / 2, seq), shapes, crisp(seq % 2 ? 1.0 : 3.5));
    Stream rng(seq, 2, 0, Purpose::Test);
    test::expect_random_changes_equal_full_evaluation(obj, w, h, static_cast<int>(shapes.size()), rng, 50, seq,
                                                      [seq](const ReferenceState& kept, const ReferenceState& fresh) {
                                                        const auto& k = static_cast<const DensityState&>(kept);
                                                        const auto& f = static_cast<const DensityState&>(fresh);
                                                        EXPECT_EQ(k.blurred, f.blurred) << seq;
                                                        EXPECT_EQ(k.tiles.sum, f.tiles.sum) << seq;
                                                      });
    if (HasFatalFailure()) return;
  }
}

}  // namespace
}  // namespace lp
