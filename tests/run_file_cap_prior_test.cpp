// The run file's cap before the writer's first flush (framework/track/run_file_cap.h): what it
// admits is decided by the record's wall_s and by the flushes it is told of, so a writer held
// back (a loaded machine, a sanitizer) is a cap never told of a flush. The rows of every
// iteration count at a prior ratio until a flush measures one; candidate rows and snapshots
// count uncompressed.
#include <gtest/gtest.h>

#include <vector>

#include "framework/track/run_file_cap.h"

namespace lp {
namespace {

IterationRecord cap_prior_record(std::int64_t i, double rate, std::span<const double> z = {}) {
  IterationRecord r;
  r.iteration = i;
  r.wall_s = static_cast<double>(i) / rate;
  r.instances = 40;
  r.z_candidates = z;
  return r;
}

// What a cap of mb_per_min allows after wall_s (run_file_cap.cpp), `share` of it.
double cap_prior_allowed(double mb_per_min, double wall_s, double share = 1.0) {
  return share * 1e6 * (1.0 + mb_per_min * wall_s / 60.0);
}

TEST(RunFileCapBeforeAFlush, HalfASecondOfRowsAtOneHundredThousandASecondIsKeptWithoutAFlush) {
  // 50,000 rows of 57 bytes, 2.85 MB uncompressed, against 1 MB + 50 MB/min (1.42 MB at 0.5 s,
  // less the 128 KB kept for the end and the 40 KB of objects): counted uncompressed, rows were
  // dropped after the first 0.17 s (16,900 kept) whenever the first flush came that late, as it
  // did at load 10 (186,855 of 197,474 rows kept). The tables hold them in a quarter of that.
  RunFileCap cap(TrackOptions{}, 1, true);
  cap.begin(40e3);
  std::int64_t kept = 0;
  for (std::int64_t i = 0; i < 50'000; ++i) kept += cap.keep_row(cap_prior_record(i, 1e5)) ? 1 : 0;
  EXPECT_EQ(kept, 50'000);
}

TEST(RunFileCapBeforeAFlush, ThePriorIsNoLowerThanTheRatioOfARealRun) {
  // Measured (h5py storage sizes over rows x 57 bytes) on default 20 s runs of strokes.png:
  // local_search, integer z sums, 0.26; in_motion (float64 z), 0.36. A prior below what the
  // file really takes would let the file pass its cap before the first flush.
  EXPECT_GE(RunFileCap::table_prior(true), 0.26);
  EXPECT_GE(RunFileCap::table_prior(false), 0.36);
  EXPECT_LT(RunFileCap::table_prior(true), 0.5);
  EXPECT_LT(RunFileCap::table_prior(false), 0.6);
}

TEST(RunFileCapBeforeAFlush, CandidateRowsCountUncompressedUntilAFlush) {
  // Rows of 125 candidates (1,000 bytes and 8 of candidate_iteration) at 1,000 iterations a
  // second under 6 MB/min: they may fill 60% of the cap, which they do at their full size (doubles
  // hardly compress), as they would have without a prior for the rows of every iteration.
  TrackOptions t;
  t.candidates_mb_per_min = 0;
  t.mb_per_min = 6;
  RunFileCap cap(t, 125, true);
  cap.begin(0.0);
  const std::vector<double> z(125, 0.5);
  double candidates = 0.0;
  for (std::int64_t i = 0; i < 2000; ++i) {
    const IterationRecord r = cap_prior_record(i, 1e3, z);
    ASSERT_TRUE(cap.keep_row(r));
    if (cap.keep_candidates(r)) {
      candidates += 1008.0;
      ASSERT_LE(candidates, cap_prior_allowed(6, r.wall_s, 0.6)) << i;
    }
  }
  // At 2 s the share is 0.6 x 1.2 MB = 720 KB: 714 rows at most, less the rows' own room.
  EXPECT_GT(candidates, 0.9 * cap_prior_allowed(6, 2.0, 0.6));
  EXPECT_LE(candidates, cap_prior_allowed(6, 2.0, 0.6));
}

TEST(RunFileCapBeforeAFlush, TheRatioAFlushMeasuresReplacesThePrior) {
  // A flush that found the file holding its rows uncompressed (ratio 1): rows count at 57 bytes
  // from there, so under 0.6 MB/min (1.01 MB at 1 s) the cap, less the 128 KB kept for the end,
  // holds the 1,000 rows before the flush and (1.01 MB - 131,072 - 1,024 x 64 - 57,000) / 57 more
  // (the final pattern of 40 instances takes a whole chunk of 1,024 rows).
  TrackOptions t;
  t.mb_per_min = 0.6;
  RunFileCap cap(t, 1, true);
  cap.begin(0.0);
  for (std::int64_t i = 0; i < 1000; ++i) ASSERT_TRUE(cap.keep_row(cap_prior_record(i, 1e6)));
  cap.flushed(57.0 * 1000, {57.0 * 1000, 0.0, 0.0}, {57.0 * 1000, 0.0, 0.0});
  std::int64_t kept = 0;
  for (std::int64_t i = 1000; i < 100'000; ++i) kept += cap.keep_row(cap_prior_record(i, 1e5)) ? 1 : 0;
  const double room = cap_prior_allowed(0.6, 1.0) - 131072.0 - 64.0 * 1024 - 57.0 * 1000;
  EXPECT_NEAR(static_cast<double>(kept), room / 57.0, 2.0);
}

}  // namespace
}  // namespace lp
