// The motion a one-instance change leaves alone (issue 25, item 1): patterns with ids and stored
// groups move by identity; every other pattern moves bit for bit as the previous release did.
#include <gtest/gtest.h>

#include <cstring>
#include <limits>
#include <map>

#include <tbb/global_control.h>

#include "framework/animate/frame_options.h"
#include "framework/animate/fuzzy_cmeans.h"
#include "framework/animate/guide_groups.h"
#include "framework/animate/identity_motion.h"
#include "framework/animate/motion.h"
#include "framework/core/rng.h"
#include "framework/objective/change_set.h"
#include "tests/support/legacy_motion.h"
#include "tests/support/random_pattern.h"

namespace lp {
namespace {

// FNV-1a over the bytes of every pose's placement: one number that any changed bit changes.
struct PoseHash {
  std::uint64_t h = 1469598103934665603ull;
  void add(const void* p, std::size_t n) {
    const auto* b = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ b[i]) * 1099511628211ull;
  }
  void add(const Pattern& pose) {
    for (const Instance& in : pose.instances) {
      add(&in.x, sizeof in.x);
      add(&in.y, sizeof in.y);
      add(in.rotation.data(), sizeof in.rotation);
    }
  }
};

bool same_pose(const Instance& a, const Instance& b) {
  return std::memcmp(&a.x, &b.x, sizeof a.x) == 0 && std::memcmp(&a.y, &b.y, sizeof a.y) == 0 &&
         std::memcmp(a.rotation.data(), b.rotation.data(), sizeof a.rotation) == 0;
}

AnimationOptions options(bool loop, int pool) {
  AnimationOptions o;
  o.seed = 11;
  o.loop = loop;
  o.signal_pool = pool;
  o.instance.offset = 6;  // above the range: the clamps take part
  o.instance.offset_range = 3;
  return o;
}

template <class M>
std::uint64_t frames_hash(const Pattern& base, const AnimationOptions& o, long long frames) {
  M m(base, o, frames);
  Pattern pose;
  PoseHash h;
  for (long long f = 0; f < frames; ++f) {
    m.next(pose);
    h.add(pose);
  }
  return h.h;
}

// Stored groups and ids 5, 8, 11, ... (not the indices): what an optimized pattern has.
Pattern identity_pattern(int count, std::uint64_t seed) {
  Pattern p = test::random_pattern(320, 240, count, 8, 20, seed);
  p.has_ids = true;
  for (std::size_t i = 0; i < p.instances.size(); ++i) p.instances[i].id = 5 + 3 * i;
  p.groups.fuzzifier = 2.0;
  p.groups.centres = {{60, 50}, {250, 60}, {160, 200}, {40, 220}};
  return p;
}

TEST(AnimIdentity, PatternsWithoutStoredGroupsMoveAsThePreviousRelease) {
  // 40 instances under a pool of 16: own signals and pooled ones at their shifts, both motions.
  for (bool loop : {true, false})
    for (int pool : {1024, 16}) {
      Pattern base = test::random_pattern(320, 240, 40, 8, 20, 7);
      const AnimationOptions o = options(loop, pool);
      const std::uint64_t legacy = frames_hash<test::LegacyMotion>(base, o, 90);
      EXPECT_EQ(frames_hash<Motion>(base, o, 90), legacy) << "loop " << loop << " pool " << pool;
      // Ids alone (no stored groups) still move by index: the file gets the version-1 motion.
      base.has_ids = true;
      for (std::size_t i = 0; i < base.instances.size(); ++i) base.instances[i].id = 1000 - i;
      EXPECT_EQ(frames_hash<Motion>(base, o, 90), legacy) << "loop " << loop << " pool " << pool;
    }
}

TEST(AnimIdentity, TheFrozenCopyIsThePreviousReleasesBits) {
  // Pinned from main at 214b839 (its own Motion, built and run there, before identities): if a
  // shared piece (the excitation, the oscillator, fuzzy C-means) changes its bits, this says so.
  const Pattern base = test::random_pattern(320, 240, 40, 8, 20, 7);
  EXPECT_EQ(frames_hash<test::LegacyMotion>(base, options(true, 16), 90), 17564322055667249444ull);
  EXPECT_EQ(frames_hash<test::LegacyMotion>(base, options(false, 1024), 90), 18072893652481527645ull);
}

// Every instance of `small` (the base with one instance deleted or added) has, frame by frame,
// the pose of the same id in the base's motion.
void expect_others_unmoved(const Pattern& base, const Pattern& changed, const AnimationOptions& o, long long frames) {
  Motion a(base, o, frames), b(changed, o, frames);
  Pattern pa, pb;
  std::map<std::uint64_t, std::size_t> index_of;
  for (std::size_t i = 0; i < base.instances.size(); ++i) index_of[base.instances[i].id] = i;
  std::size_t compared = 0;
  for (long long f = 0; f < frames; ++f) {
    a.next(pa);
    b.next(pb);
    for (std::size_t i = 0; i < pb.instances.size(); ++i) {
      const auto it = index_of.find(pb.instances[i].id);
      if (it == index_of.end()) continue;  // the added one
      ASSERT_TRUE(same_pose(pa.instances[it->second], pb.instances[i]))
          << "frame " << f << " id " << pb.instances[i].id;
      ++compared;
    }
  }
  EXPECT_GE(compared, static_cast<std::size_t>(frames) * (base.instances.size() - 1));
}

TEST(AnimIdentity, DeletingOrAddingOneInstanceLeavesEveryOtherPoseBitIdentical) {
  // Pool 64: ids past it share pooled signals; 1024: above the count, which must not size it.
  for (auto [loop, pool] : {std::pair{true, 64}, std::pair{false, 64}, std::pair{true, 1024}}) {
    const AnimationOptions o = options(loop, pool);
    const Pattern base = identity_pattern(120, 3);
    for (std::int32_t gone : {0, 37, 119}) {
      ChangeSet del;
      del.removed = {gone};
      Pattern changed;
      apply_change(base, del, changed);
      expect_others_unmoved(base, changed, o, 75);
    }
    ChangeSet add;
    add.added = {test::random_pattern(320, 240, 1, 8, 20, 99).instances[0]};
    Pattern grown;
    apply_change(base, add, grown);
    ASSERT_EQ(grown.instances.back().id, next_instance_id(base));
    expect_others_unmoved(base, grown, o, 75);
  }
}

TEST(AnimIdentity, TheVersionOneMotionDoesMoveOthersSoTheTestAboveCanFail) {
  Pattern base = identity_pattern(120, 3);
  base.groups = {};  // version-1 motion: groups from every centre, streams by index
  ChangeSet del;
  del.removed = {0};
  Pattern changed;
  apply_change(base, del, changed);
  Motion a(base, options(true, 64), 20), b(changed, options(true, 64), 20);
  Pattern pa, pb;
  a.next(pa);
  b.next(pb);
  std::size_t same = 0;
  for (std::size_t i = 0; i < pb.instances.size(); ++i) same += same_pose(pa.instances[i + 1], pb.instances[i]);
  EXPECT_LT(same, pb.instances.size() / 2);
}

TEST(AnimIdentity, GroupsComeFromTheStoredCentresAndTheId) {
  const Pattern base = identity_pattern(200, 5);
  Motion m(base, options(true, 1024), 10);
  ASSERT_EQ(m.groups(), 4);
  std::vector<double> row;
  for (std::size_t i = 0; i < base.instances.size(); ++i) {
    const Instance& in = base.instances[i];
    fcm_memberships({in.x, in.y}, base.groups.centres, 2.0, row);
    Stream draw(11, in.id, 0, Purpose::Groups, 1);
    EXPECT_EQ(m.group_of()[i], draw_group(row.data(), 4, draw.uniform()));
  }
}

TEST(AnimIdentity, PosingOntoACopyWritesEveryMovedFieldFromTheTables) {
  // in_motion copies a change once and poses it frame after frame (pose_moved_fields): each moved
  // field must come from the base and the tables (group + instance offset, as pose() sums them),
  // none from what the copy held before.
  const Pattern base = identity_pattern(60, 3);
  const IdentityMotion m(base.groups, options(true, 1024), 40);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  int moved = 0;  // poses away from the base: the motion is not zero
  for (const Instance& in : base.instances) {
    const MotionKey key = m.key(in);
    for (const long long t : {0LL, 13LL, 39LL}) {
      const auto g = m.group_offset(key.group, t);
      const InstanceOffset off = m.instance_offset(key, t);
      Instance want = in, stale = in, posed;
      want.x = in.x + g[0] + off.dx;
      want.y = in.y + g[1] + off.dy;
      for (int k = 0; k < 3; ++k) want.rotation[k] = in.rotation[k] + off.rotation[k];
      stale.x = stale.y = nan;
      stale.rotation = {nan, nan, nan};
      m.pose_moved_fields(in, m.rows(key), t, stale);
      m.pose(in, key, t, posed);
      EXPECT_TRUE(same_pose(stale, want)) << in.id << " at " << t;
      EXPECT_TRUE(same_pose(posed, want)) << in.id << " at " << t;
      moved += want.x != in.x && want.rotation[2] != in.rotation[2];
    }
  }
  EXPECT_GT(moved, 150);
}

TEST(AnimIdentity, TheSignalPoolHoldsOnlyTheEntriesInUse) {
  // Three instances, one with an id far past the pool: three pool entries are made (5 axes x 50
  // frames each), not the pool's 1024, and the far one still loops.
  const AnimationOptions o = options(true, 1024);
  Pattern base = identity_pattern(3, 1);
  base.instances[2].id = 4'000'000'000ull;
  Motion m(base, o, 50);
  EXPECT_EQ(m.signal_floats(), std::size_t{4 * 2 * 50 + 3 * 5 * 50});
  Pattern first, pose;
  m.next(first);
  for (int f = 1; f <= 50; ++f) m.next(pose);  // frame 50 is frame 0 again
  for (std::size_t i = 0; i < 3; ++i) EXPECT_NEAR(pose.instances[i].x, first.instances[i].x, 1e-6);
}

TEST(AnimIdentity, ColourDrawsFollowTheIdUnderTheIdentityMotion) {
  FrameOptions f;
  for (float k = 0; k < 16; ++k) f.palette.push_back({k / 16, 0.5f, 1 - k / 16});
  Pattern base = identity_pattern(40, 4), fewer = base;
  fewer.instances.erase(fewer.instances.begin());
  apply_colors(base, f, 9);
  apply_colors(fewer, f, 9);
  for (std::size_t i = 0; i < fewer.instances.size(); ++i)
    EXPECT_EQ(fewer.instances[i].color, base.instances[i + 1].color) << i;
  // The version-1 motion keeps the index's draws, as the previous release did.
  Pattern legacy = identity_pattern(40, 4), plain = test::random_pattern(320, 240, 40, 8, 20, 4);
  legacy.groups = {};
  apply_colors(legacy, f, 9);
  apply_colors(plain, f, 9);
  for (std::size_t i = 0; i < plain.instances.size(); ++i)
    EXPECT_EQ(legacy.instances[i].color, plain.instances[i].color);
}

Image stroke_guide() {
  Image g(200, 150, 1, 0.0f);
  for (int y = 0; y < 150; ++y)
    for (int x = 0; x < 200; ++x)
      if ((x > 20 && x < 60 && y > 20 && y < 130) || (x > 120 && x < 190 && y > 90 && y < 110)) g.at(x, y) = 1.0f;
  return g;
}

TEST(AnimIdentity, SameSeedSameBitsAtOneTwoAndEightThreads) {
  std::vector<std::uint64_t> hashes;
  std::vector<MotionGroups> groups;
  for (int threads : {1, 2, 8}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    AnimationOptions o = options(true, 64);
    o.groups = 3;
    Pattern base = identity_pattern(150, 2);
    base.groups = guide_groups(stroke_guide(), o);
    groups.push_back(base.groups);
    hashes.push_back(frames_hash<Motion>(base, o, 60));
  }
  EXPECT_EQ(groups[0].centres.size(), 3u);
  EXPECT_EQ(groups[1], groups[0]);
  EXPECT_EQ(groups[2], groups[0]);
  EXPECT_EQ(hashes[1], hashes[0]);
  EXPECT_EQ(hashes[2], hashes[0]);
}

TEST(AnimIdentity, GuideGroupsSitOnTheLight) {
  AnimationOptions o;
  o.groups = 2;
  const MotionGroups g = guide_groups(stroke_guide(), o);
  ASSERT_EQ(g.centres.size(), 2u);
  // One centre in each stroke: the tall one around x 40, the wide one around y 100.
  const bool first_tall = g.centres[0][0] < 90;
  const auto& tall = g.centres[first_tall ? 0 : 1];
  const auto& wide = g.centres[first_tall ? 1 : 0];
  EXPECT_NEAR(tall[0], 40, 8);
  EXPECT_NEAR(wide[1], 100, 8);
  o.groups = 0;  // auto: from the light, 40 x 110 + 70 x 20 pixels
  EXPECT_EQ(guide_groups(stroke_guide(), o).centres.size(), 2u);
  const MotionGroups dark = guide_groups(Image(50, 40, 1, 0.0f), o);
  ASSERT_EQ(dark.centres.size(), 1u);
  EXPECT_EQ(dark.centres[0][0], 25.0);
}

}  // namespace
}  // namespace lp
