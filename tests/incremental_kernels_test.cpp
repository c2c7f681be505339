// The pieces of the one-instance fast path against plain references: the runs reported straight
// from the rasterizer against those of the general change walk, pixel for pixel and in the same
// order, with the arriving spans it keeps for the span cache; and the projections against
// Eigen's product and the gathered loop, bit for bit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <vector>

#include "framework/core/rng.h"
#include "framework/objective/change_runs.h"
#include "framework/render/raster.h"
#include "tests/support/test_shapes.h"

namespace lp {
namespace {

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

// Per-pixel sums of d over the runs, and whether they came rows ascending, a row's runs left to
// right without overlapping.
struct RunImage {
  std::vector<int> d;
  bool in_order = true;
  int last_row = std::numeric_limits<int>::min(), last_x1 = 0;
  explicit RunImage(const Pattern& p) : d(static_cast<std::size_t>(p.width) * p.height, 0) {}
  auto adder(int width) {
    return [this, width](int y, int x0, int x1, int dd) {
      in_order = in_order && x0 < x1 && (y > last_row || (y == last_row && x0 >= last_x1));
      last_row = y;
      last_x1 = x1;
      for (int x = x0; x < x1; ++x) d[static_cast<std::size_t>(y) * width + x] += dd;
    };
  }
};

bool same_footprint(const Footprint& a, const Footprint& b) {
  return a.x0 == b.x0 && a.y0 == b.y0 && a.x1 == b.x1 && a.y1 == b.y1;
}

// A random change of one instance: removed, added, moved a little or replaced by another.
ChangeSet one_instance_change(const Scene& s, Stream& rng) {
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
  return c;
}

TEST(OneInstanceRuns, EqualTheGeneralWalkPixelForPixelForMovesAdditionsAndRemovals) {
  namespace detail = change_runs_detail;
  int fast = 0;
  for (std::uint64_t seed = 0; seed < 60; ++seed) {
    Scene s(seed);
    Stream rng(seed, 1, 0, Purpose::Test);
    for (int k = 0; k < 40; ++k) {
      const ChangeSet c = one_instance_change(s, rng);
      RunImage quick(s.pattern), general(s.pattern);
      ChangeRunScratch qs, gs;
      Footprint fq, fg;
      const int w = s.pattern.width, h = s.pattern.height;
      const bool taken = detail::for_each_run_of_one_instance<true>(s.cache, c, s.shapes, w, h, qs, fq, quick.adder(w));
      const std::size_t split = detail::collect_change(s.cache, c, s.shapes, w, h, gs, fg);
      detail::for_each_collected_run(gs, split, fg, general.adder(w));
      const Instance* arriving = c.added.empty() ? (c.replaced.empty() ? nullptr : &c.replaced[0].second) : &c.added[0];
      const bool convex = !arriving || !s.shapes[static_cast<std::size_t>(arriving->shape)]->convex_loop.empty();
      ASSERT_EQ(taken, convex) << "seed " << seed << " change " << k;
      EXPECT_TRUE(general.in_order) << "seed " << seed << " change " << k;
      if (!taken) continue;
      ++fast;
      EXPECT_EQ(quick.d, general.d) << "seed " << seed << " change " << k;
      EXPECT_TRUE(quick.in_order) << "seed " << seed << " change " << k;
      EXPECT_TRUE(same_footprint(fq, fg)) << "seed " << seed << " change " << k;
      // What update_span_cache() reads: the arriving spans and their bounds, as collected.
      ASSERT_EQ(qs.arrival_start.size(), gs.arrival_start.size());
      ASSERT_EQ(qs.spans.size(), gs.spans.size() - split);
      for (std::size_t i = 0; i < qs.spans.size(); ++i) {
        const PixelSpan &a = qs.spans[i], &b = gs.spans[split + i];
        ASSERT_TRUE(a.y == b.y && a.x0 == b.x0 && a.x1 == b.x1) << "seed " << seed << " change " << k;
      }
      ASSERT_EQ(qs.arrival_bounds.size(), gs.arrival_bounds.size());
      if (!qs.arrival_bounds.empty()) {
        EXPECT_TRUE(same_footprint(qs.arrival_bounds[0], gs.arrival_bounds[0]));
      }
      if (testing::Test::HasFailure()) return;
    }
  }
  EXPECT_GT(fast, 1000);
}

TEST(OneInstanceRuns, LeaveEveryOtherChangeToTheGeneralWalk) {
  Scene s(3);
  ChangeRunScratch cs;
  Footprint f;
  int calls = 0;
  auto count = [&](int, int, int, int) { ++calls; };
  ChangeSet two;
  two.removed = {0, 1};
  EXPECT_FALSE(change_runs_detail::for_each_run_of_one_instance<false>(s.cache, two, s.shapes, 61, 47, cs, f, count));
  ChangeSet none;
  EXPECT_FALSE(change_runs_detail::for_each_run_of_one_instance<false>(s.cache, none, s.shapes, 61, 47, cs, f, count));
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
      ASSERT_TRUE(same_bits(e.x(), a.screen[v].x()) && same_bits(e.y(), a.screen[v].y()))
          << "instance " << k << " vertex " << v;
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
      ASSERT_TRUE(same_bits(loop.p[i].x(), gathered.p[i].x()) && same_bits(loop.p[i].y(), gathered.p[i].y()))
          << "instance " << k;
  }
}

}  // namespace
}  // namespace lp
