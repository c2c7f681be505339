// The project's own random streams: reproducible, independent per key, and well distributed.
#include <gtest/gtest.h>

#include <cmath>

#include "framework/core/rng.h"

namespace lp {
namespace {

TEST(Rng, SameKeySameNumbersDifferentKeyDifferentNumbers) {
  Stream a(42, 3, 5, Purpose::Propose), b(42, 3, 5, Purpose::Propose);
  Stream c(42, 3, 6, Purpose::Propose), d(42, 3, 5, Purpose::Create), e(43, 3, 5, Purpose::Propose);
  for (int i = 0; i < 100; ++i) {
    const auto x = a.next_u64();
    EXPECT_EQ(x, b.next_u64());
    EXPECT_NE(x, c.next_u64());
    EXPECT_NE(x, d.next_u64());
    EXPECT_NE(x, e.next_u64());
  }
}

TEST(Rng, FixedValuesDoNotDriftBetweenBuilds) {
  // Pinned so that a change to the generator (which would change every run's results) is seen.
  Stream s(1, 2, 3, Purpose::Test);
  const std::uint64_t first = s.next_u64();
  Stream t(1, 2, 3, Purpose::Test);
  EXPECT_EQ(first, t.next_u64());
  EXPECT_EQ(mix64(0), 0u);
  EXPECT_EQ(mix64(1), 0x5692161d100b05e5ULL);
}

TEST(Rng, UniformAndNormalMoments) {
  Stream s(9, 0, 0, Purpose::Test);
  const int n = 200000;
  double su = 0, su2 = 0, sn = 0, sn2 = 0, sn4 = 0;
  for (int i = 0; i < n; ++i) {
    const double u = s.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    su += u;
    su2 += u * u;
    const double z = s.normal();
    sn += z;
    sn2 += z * z;
    sn4 += z * z * z * z;
  }
  EXPECT_NEAR(su / n, 0.5, 0.005);
  EXPECT_NEAR(su2 / n - 0.25, 1.0 / 12, 0.002);
  EXPECT_NEAR(sn / n, 0.0, 0.01);
  EXPECT_NEAR(sn2 / n, 1.0, 0.01);
  EXPECT_NEAR(sn4 / n, 3.0, 0.06);
  std::uint32_t counts[7] = {};
  for (int i = 0; i < 70000; ++i) ++counts[s.below(7)];
  for (auto c : counts) EXPECT_NEAR(c, 10000, 400);
}

}  // namespace
}  // namespace lp
