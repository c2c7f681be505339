// The pieces of the one-instance fast path against plain references: FlipSum against a scalar
// loop (long runs, many runs, the largest weights), the runs reported straight from the
// rasterizer against those of the general change walk, pixel for pixel, and the projections
// against Eigen's product and the gathered loop, bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "framework/core/rng.h"
#include "framework/objective/change_runs.h"
#include "framework/objective/coverage_kernels.h"
#include "framework/objective/one_instance_runs.h"
#include "framework/render/raster.h"
#include "tests/support/test_shapes.h"

namespace lp {
namespace {

std::int64_t flips_by_loop(const std::vector<std::int32_t>& c, const std::vector<std::int32_t>& w, std::size_t row, int x0,
                           int x1, int d) {
  std::int64_t s = 0;
  for (int x = x0; x < x1; ++x)
    if (c[row + static_cast<std::size_t>(x)] == (d > 0 ? 0 : -d)) s += d > 0 ? w[row + static_cast<std::size_t>(x)] : -w[row + static_cast<std::size_t>(x)];
  return s;
}

TEST(FlipSum, EqualsAScalarLoopOnRandomRunsOfEveryLength) {
  for (const int width : {1, 7, 64, 1000, 20000}) {
    const int rows = 6;
    const std::size_t n = static_cast<std::size_t>(width) * rows;
    std::vector<std::int32_t> c(n + coverage::kSpanPad), w(n + coverage::kSpanPad);
    Stream rng(static_cast<std::uint64_t>(width), 0, 0, Purpose::Test);
    for (std::size_t i = 0; i < n; ++i) {
      c[i] = static_cast<std::int32_t>(rng.below(4));
      w[i] = static_cast<std::int32_t>(rng.below(131071)) - 65535;  // every weight U - 2G can take
    }
    coverage::FlipSum sum(width);
    std::int64_t expect = 0;
    for (int k = 0; k < 3000; ++k) {
      const auto row = static_cast<std::size_t>(rng.below(rows)) * static_cast<std::size_t>(width);
      int x0 = static_cast<int>(rng.below(static_cast<std::uint32_t>(width)));
      int x1 = x0 + 1 + static_cast<int>(rng.below(static_cast<std::uint32_t>(width - x0)));
      if (rng.uniform() < 0.7) x1 = std::min(width, x0 + 1 + static_cast<int>(rng.below(5)));  // slivers
      const int d = static_cast<int>(rng.below(2)) ? 1 + static_cast<int>(rng.below(3)) : -1 - static_cast<int>(rng.below(3));
      sum.add(c.data() + row, w.data() + row, x0, x1, d);
      expect += flips_by_loop(c, w, row, x0, x1, d);
    }
    EXPECT_EQ(sum.value(), expect) << "width " << width;
  }
}

// Every pixel of long rows at the largest weight, added many times over: the int32 lanes must be
// spilled before they overflow (a total far beyond 2^31).
TEST(FlipSum, SpillsItsLanesBeforeTheyOverflow) {
  for (const int width : {16384, 40000}) {
    std::vector<std::int32_t> c(static_cast<std::size_t>(width) + coverage::kSpanPad, 0);
    std::vector<std::int32_t> w(c.size(), 65535);
    coverage::FlipSum sum(width);
    for (int k = 0; k < 200; ++k) sum.add(c.data(), w.data(), 0, width, 1);
    EXPECT_EQ(sum.value(), std::int64_t{200} * width * 65535) << "width " << width;
  }
}

// A reference pattern of the test shapes and its span cache, at 61 x 47.
struct Scene {
  ShapeSet shapes = test::every_fill_path_shapes();
  Pattern pattern;
  SpanCache cache;
  RasterScratch raster;
  explicit Scene(std::uint64_t seed) {
    pattern.width = 61;
    pattern.height = 47;
    Stream rng(seed, 0, 0, Purpose::Test);
    for (int i = 0; i < 6; ++i) pattern.instances.push_back(instance(rng));
    cache.build(pattern, shapes, pattern.width, pattern.height, raster);
  }
  Instance instance(Stream& rng) const {
    Instance in;
    in.x = rng.uniform(-10, 71);
    in.y = rng.uniform(-10, 57);
    in.scale = rng.uniform() < 0.1 ? rng.uniform(40, 120) : rng.uniform(0.5, 25);
    in.rotation = {rng.uniform(-70, 70), rng.uniform(-70, 70), rng.uniform(-180, 180)};
    in.shape = static_cast<int>(rng.below(static_cast<std::uint32_t>(shapes.size())));
    return in;
  }
};

// Per-pixel sums of d over the runs, and the rows in the order reported.
struct RunImage {
  std::vector<int> d;
  bool rows_in_order = true;
  int last_row = std::numeric_limits<int>::min();
  explicit RunImage(const Pattern& p) : d(static_cast<std::size_t>(p.width) * p.height, 0) {}
  auto adder(int width) {
    return [this, width](int y, int x0, int x1, int dd) {
      rows_in_order = rows_in_order && y >= last_row;
      last_row = y;
      for (int x = x0; x < x1; ++x) d[static_cast<std::size_t>(y) * width + x] += dd;
    };
  }
};

TEST(OneInstanceRuns, EqualTheGeneralWalkPixelForPixelForMovesAdditionsAndRemovals) {
  int fast = 0;
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    Scene s(seed);
    Stream rng(seed, 1, 0, Purpose::Test);
    for (int k = 0; k < 40; ++k) {
      ChangeSet c;
      const auto i = static_cast<std::int32_t>(rng.below(static_cast<std::uint32_t>(s.pattern.instances.size())));
      const int kind = static_cast<int>(rng.below(4));
      if (kind == 0) c.removed.push_back(i);
      else if (kind == 1) c.added.push_back(s.instance(rng));
      else {
        Instance in = kind == 2 ? s.pattern.instances[static_cast<std::size_t>(i)] : s.instance(rng);
        in.x += rng.normal(0, 2);
        in.y += rng.normal(0, 2);
        in.rotation[2] += rng.normal(0, 10);
        c.replaced.emplace_back(i, in);
      }
      RunImage quick(s.pattern), general(s.pattern);
      ChangeRunScratch cs;
      Footprint fq, fg;
      const bool taken = for_each_run_of_one_instance(s.cache, c, s.shapes, s.pattern.width, s.pattern.height, s.raster, fq,
                                                      quick.adder(s.pattern.width));
      const std::size_t split = collect_change(s.cache, c, s.shapes, s.pattern.width, s.pattern.height, cs, fg);
      for_each_run(cs, c, split, fg, general.adder(s.pattern.width));
      const Instance* arriving = c.added.empty() ? (c.replaced.empty() ? nullptr : &c.replaced[0].second) : &c.added[0];
      const bool convex = !arriving || !s.shapes[static_cast<std::size_t>(arriving->shape)]->convex_loop.empty();
      ASSERT_EQ(taken, convex) << "seed " << seed << " change " << k;
      if (!taken) continue;
      ++fast;
      EXPECT_EQ(quick.d, general.d) << "seed " << seed << " change " << k;
      EXPECT_TRUE(quick.rows_in_order);
      EXPECT_TRUE(fq.x0 == fg.x0 && fq.y0 == fg.y0 && fq.x1 == fg.x1 && fq.y1 == fg.y1) << "seed " << seed << " change " << k;
      if (testing::Test::HasFailure()) return;
    }
  }
  EXPECT_GT(fast, 1000);
}

TEST(OneInstanceRuns, LeaveEveryOtherChangeToTheGeneralWalk) {
  Scene s(3);
  Footprint f;
  int calls = 0;
  auto count = [&](int, int, int, int) { ++calls; };
  ChangeSet two;
  two.removed = {0, 1};
  EXPECT_FALSE(for_each_run_of_one_instance(s.cache, two, s.shapes, 61, 47, s.raster, f, count));
  ChangeSet none;
  EXPECT_FALSE(for_each_run_of_one_instance(s.cache, none, s.shapes, 61, 47, s.raster, f, count));
  EXPECT_EQ(calls, 0);
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(Projection, EqualsEigensProductBitForBitAndTheLoopEqualsTheGatheredPoints) {
  const ShapeSet shapes = test::every_fill_path_shapes();
  Stream rng(5, 0, 0, Purpose::Test);
  RasterScratch a, b;
  for (int k = 0; k < 3000; ++k) {
    Instance in;
    in.x = rng.uniform(-1e4, 1e4);
    in.y = rng.uniform(-1e4, 1e4);
    in.scale = std::exp(rng.uniform(-5, 8));
    in.rotation = {rng.uniform(-89, 89), rng.uniform(-89, 89), rng.uniform(-720, 720)};
    in.shape = static_cast<int>(rng.below(static_cast<std::uint32_t>(shapes.size())));
    if (k % 500 == 0) in.x = std::numeric_limits<double>::quiet_NaN();
    const Shape& shape = *shapes[static_cast<std::size_t>(in.shape)];
    const PixelBounds pb = project_instance(shape, in, 640, 480, a);
    const InstanceTransform t = instance_transform(in);
    for (std::size_t v = 0; v < shape.mesh.positions.size(); ++v) {
      const Eigen::Vector2d e = t.linear * shape.mesh.positions[v] + t.offset;
      ASSERT_TRUE(same_bits(e.x(), a.screen[v].x()) && same_bits(e.y(), a.screen[v].y())) << "instance " << k << " vertex " << v;
    }
    if (shape.convex_loop.empty()) continue;
    raster_detail::LoopPoints loop;
    const PixelBounds lb = project_loop(shape, in, 640, 480, b, loop);
    const raster_detail::LoopPoints gathered = raster_detail::gather_loop(shape, a.screen.data(), a);
    EXPECT_TRUE(lb.x0 == pb.x0 && lb.y0 == pb.y0 && lb.x1 == pb.x1 && lb.y1 == pb.y1) << "instance " << k;
    ASSERT_EQ(loop.n, gathered.n);
    EXPECT_EQ(loop.top, gathered.top);
    EXPECT_EQ(loop.bottom, gathered.bottom);
    for (int i = 0; i < loop.n; ++i)
      ASSERT_TRUE(same_bits(loop.p[i].x(), gathered.p[i].x()) && same_bits(loop.p[i].y(), gathered.p[i].y())) << "instance " << k;
  }
}

}  // namespace
}  // namespace lp
