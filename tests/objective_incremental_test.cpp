// Incremental scoring against full evaluation: every change set scored from its instances must
// equal evaluate() of the changed pattern bit for bit, and a state moved by apply_change() must
// equal one built from scratch.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <set>
#include <stdexcept>
#include <utility>
#include <vector>

#include "framework/core/rng.h"
#include "framework/objective/density.h"
#include "framework/objective/density_state.h"
#include "framework/objective/guide_units.h"
#include "framework/objective/mean_abs_difference.h"
#include "framework/objective/mean_abs_state.h"
#include "tests/support/random_change.h"
#include "tests/support/random_pattern.h"
#include "tests/support/test_shapes.h"

namespace lp {
namespace {

using test::random_change;
using test::random_instance;

// `sequences` sequences of 50 random changes on a small random guide, each change scored by
// evaluate_change() against evaluate() of the changed pattern, 60% of them applied; at the end the
// moved state must equal one made afresh (same_state). changed_pixels(ref, changed) lists the
// pixels the objective's footprint must hold. Returns the number of changes scored.
template <class Make, class Changed, class SameState>
int check_random_changes(std::uint64_t sequences, Make make, Changed changed_pixels, SameState same_state) {
  const ShapeSet shapes = test::every_fill_path_shapes();
  const int ns = static_cast<int>(shapes.size());
  int changes = 0;
  for (std::uint64_t seq = 0; seq < sequences; ++seq) {
    const int w = 37 + static_cast<int>(seq % 5) * 13, h = 29 + static_cast<int>(seq % 7) * 9;
    const auto obj = make(test::random_guide(w, h, seq), shapes, seq);
    Stream rng(seq, 1, 0, Purpose::Test);
    Pattern ref;
    ref.width = w;
    ref.height = h;
    for (int i = 0, n = static_cast<int>(rng.below(12)); i < n; ++i)
      ref.instances.push_back(random_instance(rng, w, h, ns));
    const auto scratch = obj->make_scratch();
    auto state = obj->make_reference(ref, *scratch);
    EXPECT_EQ(state->z, obj->evaluate(ref, *scratch));
    for (int step = 0; step < 50; ++step, ++changes) {
      const ChangeSet c = random_change(rng, ref, ns);
      Pattern changed;
      apply_change(ref, c, changed);
      const double full = obj->evaluate(changed, *scratch);
      Footprint f;
      EXPECT_EQ(obj->evaluate_change(*state, ref, c, *scratch, &f), full) << "sequence " << seq << " step " << step;
      for (const auto& [x, y] : changed_pixels(*obj, ref, changed))
        EXPECT_TRUE(x >= f.x0 && x < f.x1 && y >= f.y0 && y < f.y1) << "pixel " << x << "," << y << " outside";
      if (rng.uniform() < 0.6) {  // accept it
        obj->apply_change(*state, ref, c, *scratch);
        ref = changed;
        EXPECT_EQ(state->z, full);
      }
      if (testing::Test::HasFailure()) return changes;
    }
    same_state(*state, *obj->make_reference(ref, *scratch), seq);
  }
  return changes;
}

TEST(IncrementalObjective, TenThousandRandomChangesEqualFullEvaluation) {
  const auto make = [](const Image& guide, const ShapeSet& shapes, std::uint64_t) {
    return std::make_unique<MeanAbsDifference>(guide, shapes);
  };
  // Every pixel that differs between the two renders.
  const auto differing = [](const MeanAbsDifference& obj, const Pattern& ref, const Pattern& changed) {
    RasterScratch rs;
    const auto before = render_mask(ref, obj.shapes(), rs), after = render_mask(changed, obj.shapes(), rs);
    std::vector<std::pair<int, int>> px;
    for (int y = 0; y < ref.height; ++y)
      for (int x = 0; x < ref.width; ++x)
        if (before[static_cast<std::size_t>(y * ref.width + x)] != after[static_cast<std::size_t>(y * ref.width + x)])
          px.emplace_back(x, y);
    return px;
  };
  const auto same = [](const ReferenceState& moved, const ReferenceState& fresh, std::uint64_t seq) {
    const auto& a = static_cast<const MeanAbsState&>(moved);
    const auto& b = static_cast<const MeanAbsState&>(fresh);
    EXPECT_EQ(a.count, b.count) << "sequence " << seq;
    EXPECT_EQ(a.numerator, b.numerator);
    EXPECT_EQ(a.tiles.sum, b.tiles.sum);
    // A row's sums are kept up to a constant of its own (mean_abs_state.h): compared from its first.
    const auto rows = [&](const std::vector<std::uint32_t>& v) {
      const std::size_t stride = static_cast<std::size_t>(a.tiles.width) + 1;
      std::vector<std::uint32_t> out(v.size());
      for (std::size_t i = 0; i < v.size(); ++i) out[i] = v[i] - v[i - i % stride];
      return out;
    };
    EXPECT_EQ(rows(a.gain), rows(b.gain)) << "sequence " << seq;
    EXPECT_EQ(rows(a.loss), rows(b.loss)) << "sequence " << seq;
    EXPECT_FALSE(a.gain.empty());
  };
  EXPECT_EQ(check_random_changes(200, make, differing, same), 10000);
}

TEST(IncrementalObjective, DensityChangesEqualFullEvaluationAtSeveralSigmas) {
  // sigma from under a pixel (radius 2) to wider than the smallest frame's half (radius 29).
  const double sigmas[] = {0.6, 1.5, 4.0, 9.5};
  const auto make = [&](const Image& guide, const ShapeSet& shapes, std::uint64_t seq) {
    return std::make_unique<DensityObjective>(guide, shapes, sigmas[seq % 4]);
  };
  // Every pixel whose blurred render differs: the footprint is the change's grown by the radius.
  const auto differing = [](const DensityObjective& obj, const Pattern& ref, const Pattern& changed) {
    const auto s = obj.make_scratch();
    const auto a = obj.make_reference(ref, *s), b = obj.make_reference(changed, *s);
    const auto& ba = static_cast<const DensityState&>(*a).blurred;
    const auto& bb = static_cast<const DensityState&>(*b).blurred;
    std::vector<std::pair<int, int>> px;
    for (std::size_t i = 0; i < ba.size(); ++i)
      if (ba[i] != bb[i]) px.emplace_back(static_cast<int>(i) % ref.width, static_cast<int>(i) / ref.width);
    return px;
  };
  const auto same = [](const ReferenceState& moved, const ReferenceState& fresh, std::uint64_t seq) {
    const auto& a = static_cast<const DensityState&>(moved);
    const auto& b = static_cast<const DensityState&>(fresh);
    EXPECT_EQ(a.count, b.count) << "sequence " << seq;
    EXPECT_EQ(a.blurred, b.blurred);
    EXPECT_EQ(a.sum, b.sum);
    EXPECT_EQ(a.tiles.sum, b.tiles.sum);
  };
  EXPECT_EQ(check_random_changes(80, make, differing, same), 4000);
}

// Runs whose count falls by more than one (several stacked instances leave, fewer arrive) are
// scored by the masked sum, not the prefix sums: stacks of one to four copies of an instance,
// all or some of them removed, some replaced by a smaller copy.
TEST(IncrementalObjective, StackedInstancesLeavingTogetherEqualFullEvaluation) {
  const ShapeSet shapes = test::every_fill_path_shapes();
  const Image guide = test::random_guide(40, 30, 9);
  const MeanAbsDifference obj(guide, shapes);
  const auto scratch = obj.make_scratch();
  for (int shape = 0; shape < static_cast<int>(shapes.size()); ++shape)
    for (int copies = 1; copies <= 4; ++copies) {
      Pattern p;
      p.width = 40;
      p.height = 30;
      Instance in;
      in.x = 20;
      in.y = 15;
      in.scale = 12;
      in.shape = shape;
      p.instances.assign(static_cast<std::size_t>(copies), in);
      const auto state = obj.make_reference(p, *scratch);
      for (int leaving = 1; leaving <= copies; ++leaving) {
        ChangeSet c;
        for (int i = 0; i < leaving; ++i) c.removed.push_back(i);
        if (leaving > 1) {  // one of them stays, smaller
          Instance small = in;
          small.scale = 5;
          c.removed.erase(c.removed.begin());
          c.replaced.emplace_back(0, small);
        }
        Pattern changed;
        apply_change(p, c, changed);
        EXPECT_EQ(obj.evaluate_change(*state, p, c, *scratch), obj.evaluate(changed, *scratch))
            << "shape " << shape << ", " << copies << " copies, " << leaving << " leaving";
      }
    }
}

TEST(IncrementalObjective, MeanAbsRefusesAFrameWiderThanItsRowSumsHold) {
  const Image guide = test::random_guide(kPrefixMaxWidth + 1, 1, 1);
  const MeanAbsDifference obj(guide, test::every_fill_path_shapes());
  const auto scratch = obj.make_scratch();
  Pattern p;
  p.width = kPrefixMaxWidth + 1;
  p.height = 1;
  EXPECT_THROW(obj.make_reference(p, *scratch), std::invalid_argument);
}

TEST(IncrementalObjective, ResidualTilesHoldGuideMinusRender) {
  const ShapeSet shapes = test::every_fill_path_shapes();
  const int w = 50, h = 35;
  const Image guide = test::random_guide(w, h, 3);
  const MeanAbsDifference obj(guide, shapes);
  Pattern p;
  p.width = w;
  p.height = h;
  Stream rng(4, 0, 0, Purpose::Test);
  for (int i = 0; i < 15; ++i) p.instances.push_back(random_instance(rng, w, h, static_cast<int>(shapes.size())));
  const auto scratch = obj.make_scratch();
  const auto state = obj.make_reference(p, *scratch);
  const ResidualTiles* tiles = obj.residual_tiles(*state);
  ASSERT_NE(tiles, nullptr);
  RasterScratch rs;
  const auto mask = render_mask(p, shapes, rs);
  std::vector<std::int64_t> want(tiles->sum.size(), 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      want[static_cast<std::size_t>((y / 16) * 4 + x / 16)] +=
          to_guide_units(guide.at(x, y)) - (mask[y * w + x] ? kGuideUnit : 0);
  EXPECT_EQ(tiles->columns, 4);
  EXPECT_EQ(tiles->rows, 3);
  EXPECT_EQ(tiles->sum, want);
  // The last tile is clipped to 2 x 3 pixels: its mean divides by that area.
  int x0, y0, x1, y1;
  tiles->bounds(11, x0, y0, x1, y1);
  EXPECT_EQ((x1 - x0) * (y1 - y0), 2 * 3);
  EXPECT_DOUBLE_EQ(tiles->mean(11), static_cast<double>(want[11]) / (kGuideUnit * 6.0));
}

TEST(IncrementalObjective, ZIsExactInGuideUnitsAndTheLowerBoundIsTheBestBinaryRender) {
  // An 8-bit guide is exact in 1/65535 units; the brute-force sum over |G - M| in those units
  // equals evaluate() exactly, and no mask scores below z_LB.
  const int w = 23, h = 17;
  Image guide(w, h, 1);
  Stream rng(8, 0, 0, Purpose::Test);
  for (auto& v : guide.data) v = static_cast<float>(rng.below(256)) / 255.0f;
  const ShapeSet shapes = test::every_fill_path_shapes();
  const MeanAbsDifference obj(guide, shapes);
  Pattern p;
  p.width = w;
  p.height = h;
  for (int i = 0; i < 6; ++i) p.instances.push_back(random_instance(rng, w, h, static_cast<int>(shapes.size())));
  RasterScratch rs;
  const auto mask = render_mask(p, shapes, rs);
  std::int64_t sum = 0, best = 0;
  for (std::size_t i = 0; i < mask.size(); ++i) {
    const std::int32_t g = obj.guide_units()[i];
    EXPECT_EQ(g % 257, 0);  // v / 255 -> 257 v
    sum += mask[i] ? kGuideUnit - g : g;
    best += std::min(g, kGuideUnit - g);
  }
  EXPECT_EQ(obj.evaluate(p), static_cast<double>(sum) / (static_cast<double>(kGuideUnit) * w * h));
  EXPECT_EQ(obj.lower_bound(), static_cast<double>(best) / (static_cast<double>(kGuideUnit) * w * h));
  EXPECT_NEAR(obj.lower_bound(), binary_lower_bound(guide), 1e-6);
  EXPECT_LE(obj.lower_bound(), obj.evaluate(p));
}

// n instances at x = 0, 1, ..., n - 1, so a test reads which ones a change kept by their x.
Pattern numbered_pattern(int n) {
  Pattern p;
  p.width = p.height = 10;
  for (int i = 0; i < n; ++i) {
    Instance in;
    in.x = i;
    p.instances.push_back(in);
  }
  return p;
}

TEST(ChangeSet, AppliesReplacementsThenRemovalsThenAdditions) {
  Pattern p = numbered_pattern(5);
  ChangeSet c;
  Instance r;
  r.x = 42;
  c.replaced = {{1, r}};
  c.removed = {0, 3};
  Instance a;
  a.x = 7;
  c.added = {a};
  apply_change(p, c);
  ASSERT_EQ(p.instances.size(), 4u);
  EXPECT_EQ(p.instances[0].x, 42);
  EXPECT_EQ(p.instances[1].x, 2);
  EXPECT_EQ(p.instances[2].x, 4);
  EXPECT_EQ(p.instances[3].x, 7);
  ChangeSet bad;
  bad.replaced = {{2, r}};
  bad.removed = {2};
  EXPECT_THROW(apply_change(p, bad), std::invalid_argument);
  bad.replaced.clear();
  bad.removed = {3, 1};
  EXPECT_THROW(apply_change(p, bad), std::invalid_argument);
  bad.removed = {4};
  EXPECT_THROW(apply_change(p, bad), std::invalid_argument);
}

TEST(ChangeSet, MergedChangesEqualBothApplied) {
  Pattern p = numbered_pattern(6);
  ChangeSet a, b;
  Instance r;
  r.x = 40;
  a.replaced = {{4, r}};
  a.removed = {1};
  b.replaced = {{0, r}};
  b.removed = {5};
  b.added = {r};
  EXPECT_FALSE(share_instances(a, b));
  ChangeSet c = b;
  c.removed = {4};
  EXPECT_TRUE(share_instances(a, c));
  merge_changes(a, b);
  Pattern q;
  apply_change(p, a, q);
  ASSERT_EQ(q.instances.size(), 5u);
  EXPECT_EQ(q.instances[0].x, 40);  // replaced by b
  EXPECT_EQ(q.instances[1].x, 2);
  EXPECT_EQ(q.instances[3].x, 40);  // replaced by a
  EXPECT_EQ(q.instances[4].x, 40);  // b's addition
}

}  // namespace
}  // namespace lp
