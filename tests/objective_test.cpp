// z and the cell indices g_i against brute-force sums.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "framework/core/rng.h"
#include "framework/objective/difference_map.h"
#include "framework/objective/mean_abs_difference.h"
#include "framework/objective/mean_abs_state.h"
#include "framework/render/shape_loader.h"
#include "tests/support/random_pattern.h"

namespace lp {
namespace {

TEST(Objective, FusedZEqualsBruteForce) {
  const ShapeSet shapes = test::builtin_shapes();
  for (std::uint64_t seed = 1; seed <= 8; ++seed) {
    const Image guide = test::random_guide(97, 61, seed);
    const Pattern p = test::random_pattern(97, 61, 40 * static_cast<int>(seed), 2, 30, seed);
    MeanAbsDifference obj(guide, shapes);
    const auto s = obj.make_scratch();
    const double z = obj.evaluate(p, *s);
    RasterScratch rs;
    const double brute = mean_abs_difference(guide, render_mask(p, shapes, rs));
    EXPECT_NEAR(z, brute, 1e-6) << "seed " << seed;
    // Reusing the scratch (epoch stamps) gives the same value, and so does a second pattern after it.
    EXPECT_EQ(obj.evaluate(p, *s), z);
  }
}

// The 16-bit epoch wraps every 65,535 evaluations: the stamps are cleared then, and scores across
// the wrap equal those of a fresh scratch.
TEST(Objective, EpochWrapKeepsScores) {
  const ShapeSet shapes = test::builtin_shapes();
  const Image guide = test::random_guide(61, 47, 9);
  MeanAbsDifference obj(guide, shapes);
  const Pattern a = test::random_pattern(61, 47, 30, 3, 20, 1), b = test::random_pattern(61, 47, 30, 3, 20, 2);
  MeanAbsScratch fresh;
  const double za = obj.evaluate(a, fresh), zb = obj.evaluate(b, fresh);
  MeanAbsScratch s;
  obj.evaluate(a, s);
  s.epoch = 65533;
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(obj.evaluate(i % 2 ? b : a, s), i % 2 ? zb : za) << "evaluation " << i << " after epoch 65533";
  }
  EXPECT_LT(s.epoch, 10);
}

TEST(Objective, EmptyPatternScoresTheGuideMeanAndFullCoverScoresItsComplement) {
  const Image guide = test::random_guide(50, 40, 3);
  double mean = 0;
  for (float v : guide.data) mean += v;
  mean /= guide.data.size();
  Pattern p;
  p.width = 50;
  p.height = 40;
  p.shapes = {"builtin:square"};
  MeanAbsDifference obj(guide, load_shapes(p.shapes));
  EXPECT_NEAR(obj.evaluate(p), mean, 1e-5);  // the guide in units of 1/65535: half a unit per pixel at most
  Instance big;
  big.x = 25;
  big.y = 20;
  big.scale = 200;
  p.instances = {big, big};  // overlapping: still white, not more than white
  EXPECT_NEAR(obj.evaluate(p), 1.0 - mean, 1e-5);
}

TEST(Objective, CellIndicesEqualBruteForceMeans) {
  const ShapeSet shapes = test::builtin_shapes();
  const int w = 83, h = 57;
  const Image guide = test::random_guide(w, h, 5);
  const Pattern p = test::random_pattern(w, h, 60, 3, 25, 5);
  RasterScratch rs;
  const auto mask = render_mask(p, shapes, rs);
  DifferenceMap map;
  map.compute(guide, mask);
  EXPECT_NEAR(map.z(), mean_abs_difference(guide, mask), 1e-12);
  auto brute = [&](int x0, int y0, int x1, int y1) {
    double s = 0;
    int n = 0;
    for (int y = std::max(0, y0); y < std::min(h, y1); ++y)
      for (int x = std::max(0, x0); x < std::min(w, x1); ++x) {
        s += static_cast<double>(guide.at(x, y)) - mask[y * w + x];
        ++n;
      }
    return n ? s / n : 0.0;
  };
  for (int cell : {1, 7, 16, 100}) {
    const CellIndices c = compute_cell_indices(map, p, cell, 1.5);
    ASSERT_EQ(c.columns, (w + cell - 1) / cell);
    ASSERT_EQ(c.rows, (h + cell - 1) / cell);
    for (int r = 0; r < c.rows; ++r)
      for (int q = 0; q < c.columns; ++q)
        ASSERT_NEAR(c.lattice[r * c.columns + q], brute(q * cell, r * cell, (q + 1) * cell, (r + 1) * cell), 1e-9);
    for (std::size_t i = 0; i < p.instances.size(); ++i) {
      int x0, y0, x1, y1;
      instance_cell(p.instances[i], 1.5, w, h, x0, y0, x1, y1);
      ASSERT_NEAR(c.instance[i], brute(x0, y0, x1, y1), 1e-9);
    }
  }
}

// The fused path (mask into the scratch, four-row SSE2 sweep, corners only) against the full
// table of DifferenceMap: equal bit for bit, for sizes that leave column and row remainders
// (w, h mod 4), cells larger than the image, instance cells clipped at or beyond the borders,
// and a scratch reused across sizes and patterns.
// Values spread over 40 binary orders of magnitude, so partial sums in double round and any
// change in the order of the additions shows in the last bits (random_guide's values, multiples
// of about 2^-32, sum exactly at these sizes).
Image rounding_guide(int w, int h, std::uint64_t seed) {
  Image g(w, h, 1);
  Stream rng(seed, 0, 1, Purpose::Test);
  for (auto& v : g.data) v = static_cast<float>(std::ldexp(rng.uniform(), -static_cast<int>(rng.below(40))));
  return g;
}

TEST(Objective, FusedCellIndicesEqualTheTablePathExactly) {
  const ShapeSet shapes = test::builtin_shapes();
  CellScratch scratch;
  struct Case {
    int w, h, count;
    double lo, hi, factor;
    int cell;
  };
  const Case cases[] = {
      {83, 57, 60, 3, 25, 1.5, 7},    {97, 61, 120, 2, 30, 1.0, 16},
      {64, 64, 40, 5, 20, 0.7, 32},   {5, 3, 4, 1, 6, 1.0, 1},
      {3, 7, 3, 1, 4, 2.0, 2},        {130, 9, 50, 2, 15, 1.0, 100},
      {83, 57, 0, 3, 25, 1.0, 7},     {40, 41, 30, 20, 60, 3.0, 9},
      {83, 57, 200, 3, 25, 1.5, 7},   {97, 61, 120, 2, 30, 1.0, 3},
      {200, 150, 300, 4, 40, 1.0, 5}, {150, 100, 12, 60, 140, 1.0, 16}};  // spans over 64 pixels, several mask words
  std::uint64_t seed = 11;
  for (const Case& k : cases) {
    ++seed;
    const Image guide = seed % 2 ? test::random_guide(k.w, k.h, seed) : rounding_guide(k.w, k.h, seed);
    Pattern p = test::random_pattern(k.w, k.h, k.count, k.lo, k.hi, seed);
    if (!p.instances.empty()) p.instances[0].x = -3.0;  // a cell that clips to nothing
    RasterScratch rs;
    DifferenceMap map;
    map.compute(guide, render_mask(p, shapes, rs));
    const CellIndices want = compute_cell_indices(map, p, k.cell, k.factor);
    CellIndices got;
    compute_cell_indices(guide, p, shapes, k.cell, k.factor, scratch, got);
    ASSERT_EQ(got.cell_size, want.cell_size);
    ASSERT_EQ(got.columns, want.columns);
    ASSERT_EQ(got.rows, want.rows);
    ASSERT_EQ(got.lattice.size(), want.lattice.size());
    ASSERT_EQ(got.instance.size(), want.instance.size());
    for (std::size_t i = 0; i < want.lattice.size(); ++i)
      ASSERT_EQ(got.lattice[i], want.lattice[i]) << k.w << "x" << k.h << " lattice cell " << i;
    for (std::size_t i = 0; i < want.instance.size(); ++i)
      ASSERT_EQ(got.instance[i], want.instance[i]) << k.w << "x" << k.h << " instance " << i;
    // The scratch's mask is left clear: a second call on the same pattern gives the same bits.
    CellIndices again;
    compute_cell_indices(guide, p, shapes, k.cell, k.factor, scratch, again);
    ASSERT_EQ(again.lattice, got.lattice);
    ASSERT_EQ(again.instance, got.instance);
  }
}

TEST(Objective, FusedCellIndicesRefuseAGuideOfAnotherSize) {
  const ShapeSet shapes = test::builtin_shapes();
  CellScratch scratch;
  CellIndices c;
  const Pattern p = test::random_pattern(20, 10, 3, 2, 5, 1);
  EXPECT_THROW(compute_cell_indices(test::random_guide(20, 11, 1), p, shapes, 4, 1.0, scratch, c),
               std::invalid_argument);
}

}  // namespace
}  // namespace lp
