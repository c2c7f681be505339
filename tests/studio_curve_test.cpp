// The studio's live curve keeps its first row, the starting pattern (iteration -1), however long
// the run: the page and the browser test measure the descent from it (issue #29, item 24). The
// thinning that keeps a long run's curve short once dropped it with every odd row.
#include <gtest/gtest.h>

#include "app/studio/live_observer.h"

namespace lp::studio {
namespace {

TEST(StudioCurve, TheStartingPatternSurvivesTheThinning) {
  Job job;
  LiveObserver live(job, 0);
  RunInfo info;
  info.z_initial = 0.9;
  live.begin(info, Pattern{});
  IterationRecord r;
  const auto n = static_cast<std::int64_t>(3 * LiveObserver::kMaxCurve);  // thinned twice
  for (r.iteration = 0; r.iteration < n; ++r.iteration) {
    r.z_reference = 0.5;
    live.on_iteration(r, Pattern{});
  }
  ASSERT_GT(job.stride, 1);
  ASSERT_FALSE(job.curve.empty());
  EXPECT_EQ(job.curve.front().iteration, -1);
  EXPECT_EQ(job.curve.front().z_reference, 0.9);
  EXPECT_LE(job.curve.size(), LiveObserver::kMaxCurve);
  for (std::size_t i = 1; i < job.curve.size(); ++i) EXPECT_EQ(job.curve[i].iteration % job.stride, 0) << i;
}

}  // namespace
}  // namespace lp::studio
