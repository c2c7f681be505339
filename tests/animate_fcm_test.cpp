// Fuzzy C-means on instance centres.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "framework/animate/fuzzy_cmeans.h"
#include "framework/core/rng.h"

namespace lp {
namespace {

std::vector<std::array<double, 2>> three_blobs(std::vector<int>* truth) {
  const std::array<std::array<double, 2>, 3> centre = {{{100, 100}, {900, 150}, {500, 800}}};
  std::vector<std::array<double, 2>> pts;
  Stream s(11, 0, 0, Purpose::Test);
  for (int i = 0; i < 300; ++i) {
    const int c = i % 3;
    pts.push_back({centre[c][0] + 30 * s.normal(), centre[c][1] + 30 * s.normal()});
    if (truth) truth->push_back(c);
  }
  return pts;
}

TEST(FuzzyCMeans, MembershipsSumToOne) {
  const auto pts = three_blobs(nullptr);
  FuzzyCMeansOptions o;
  o.clusters = 5;
  const auto r = fuzzy_cmeans(pts, o);
  ASSERT_EQ(r.clusters, 5);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    double sum = 0.0;
    for (int j = 0; j < r.clusters; ++j) {
      EXPECT_GE(r.at(i, j), 0.0);
      sum += r.at(i, j);
    }
    EXPECT_NEAR(sum, 1.0, 1e-12);
  }
}

TEST(FuzzyCMeans, FindsThreeWellSeparatedClusters) {
  std::vector<int> truth;
  const auto pts = three_blobs(&truth);
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    FuzzyCMeansOptions o;
    o.clusters = 3;
    o.seed = seed;
    const auto r = fuzzy_cmeans(pts, o);
    EXPECT_TRUE(r.converged);
    // Each true blob maps to one cluster, the three clusters are distinct, and every point
    // belongs to its blob's cluster with membership above 0.9.
    std::array<int, 3> label{};
    for (int c = 0; c < 3; ++c) {
      const std::size_t i = static_cast<std::size_t>(c);  // points 0, 1, 2 are one per blob
      label[c] = static_cast<int>(std::max_element(r.membership.begin() + i * 3, r.membership.begin() + i * 3 + 3) -
                                  (r.membership.begin() + i * 3));
    }
    EXPECT_EQ(std::set<int>(label.begin(), label.end()).size(), 3u);
    for (std::size_t i = 0; i < pts.size(); ++i) EXPECT_GT(r.at(i, label[truth[i]]), 0.9) << "point " << i;
  }
}

TEST(FuzzyCMeans, DrawGroupFollowsAccumulatedMemberships) {
  FuzzyCMeansResult r;
  r.clusters = 3;
  r.membership = {0.2, 0.5, 0.3};
  EXPECT_EQ(draw_group(r, 0, 0.0), 0);
  EXPECT_EQ(draw_group(r, 0, 0.19), 0);
  EXPECT_EQ(draw_group(r, 0, 0.2), 1);
  EXPECT_EQ(draw_group(r, 0, 0.69), 1);
  EXPECT_EQ(draw_group(r, 0, 0.71), 2);
  EXPECT_EQ(draw_group(r, 0, 0.999999), 2);
}

TEST(FuzzyCMeans, FewerDistinctPointsThanClustersAndCoincidentPoints) {
  const std::vector<std::array<double, 2>> pts = {{1, 1}, {1, 1}, {5, 5}};
  FuzzyCMeansOptions o;
  o.clusters = 4;
  const auto r = fuzzy_cmeans(pts, o);
  EXPECT_LE(r.clusters, 3);
  for (double m : r.membership) EXPECT_TRUE(std::isfinite(m));
}

}  // namespace
}  // namespace lp
