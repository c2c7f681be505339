// The run file's snapshots against its candidate rows (framework/track/run_file_cap.h): the rows
// of every iteration and the snapshots come before candidate rows. Candidate rows are asked for
// at every iteration, snapshots only at accepts, so candidate rows that might fill the file's six
// tenths left no room when a snapshot came (one snapshot in 4 s of a model at 100,000
// iterations a second). And a snapshot's instances go to uncompressed chunks of 4,096 rows,
// allocated whole: priced at its rows, the first snapshot cost far more than it was counted at
// before a flush measured it. No clock: the records' wall_s and the flushes the tests tell the
// cap of are all it judges by.
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "framework/track/run_file_cap.h"
#include "tests/support/run_file_cap_model.h"

namespace lp {
namespace {

// 4 s at 100,000 iterations a second, one candidate (every iteration's candidate row asked for),
// from `first_accept` on an accept and a snapshot of 12 KB every 100 iterations, a flush every
// 10,000 finding rows stored at 0.082 of their 57 bytes (4.7 bytes, as measured), candidate rows
// at 0.9 and snapshots at 1. The rows take about 56% of the cap; once snapshots are asked for, a
// candidate row may take only what the six tenths leave beside the room the snapshots' quarter
// has not filled. Returns the snapshots kept.
std::int64_t cap_snapshots_model(std::int64_t first_accept) {
  TrackOptions t;  // 50 MB/min, 1 MB of slack, candidate rows up to 20 MB/min of their own
  RunFileCap cap(t, 1, true);
  cap.begin(40e3);
  const std::vector<double> z(1, 0.5);
  RunFileCap::ByKind queued{};
  auto truth = [](const RunFileCap::ByKind& raw) { return 40e3 + 0.082 * raw[0] + 0.9 * raw[1] + raw[2]; };
  std::int64_t rows = 0, snapshots = 0;
  double carried = 0.0;
  bool asked = false;  // for a snapshot: from the first accept
  for (std::int64_t i = 0; i < 400'000; ++i) {
    IterationRecord r = test::cap_model_record(i, static_cast<double>(i) / 1e5, i >= first_accept && i % 100 == 99);
    r.z_candidates = z;
    asked = asked || r.accepted;
    if (!cap.keep_row(r)) continue;
    ++rows;
    queued[0] += RunFileCap::raw_row_bytes(r);
    if (cap.keep_candidates(r)) {
      queued[1] += RunFileCap::raw_candidate_bytes(1);
      const double quarter = asked ? test::cap_model_allowed(50, r.wall_s, 0.25) : 0.0;
      EXPECT_LE(truth(queued) + std::max(0.0, quarter - queued[2]), test::cap_model_allowed(50, r.wall_s, 0.6))
          << "candidate row " << i;
      if (::testing::Test::HasFailure()) return -1;
    }
    if (r.accepted && cap.keep_snapshot(r, 12e3)) queued[2] += 12e3, ++snapshots;
    if (r.accepted) carried += 0.082 * 57.0;
    EXPECT_LE(truth(queued) + test::kCapModelClosing, test::cap_model_allowed(50, r.wall_s) + carried) << i;
    if (::testing::Test::HasFailure()) return -1;
    if (i % 10'000 == 9'999) cap.flushed(truth(queued), queued, {0.082 * queued[0], 0.9 * queued[1], queued[2]});
  }
  EXPECT_GT(rows, 399'000);
  return snapshots;
}

TEST(RunFileCapSnapshots, CandidateRowsLeaveTheSnapshotsTheirShare) {
  // Candidate rows took the room the snapshots' quarter had left, which the rows' growth then
  // filled: 24 snapshots got in (of a quarter of 4.3 MB); now 34.
  EXPECT_GT(cap_snapshots_model(0), 30);
}

TEST(RunFileCapSnapshots, SnapshotsFirstAskedForLateTakeTheGrowthUntilTheyHaveTheirShare) {
  // Accepts from 1 s on, when candidate rows have filled the six tenths: from the first snapshot
  // asked for, candidate rows wait while the snapshots take what the cap's growth leaves.
  EXPECT_GT(cap_snapshots_model(100'000), 4);  // 8
}

TEST(RunFileCapSnapshots, ASnapshotIsPricedByTheChunksItIsTheFirstToReach) {
  RunFileCap cap(TrackOptions{}, 1, true);
  cap.begin(0.0);
  const RunFileCap::Snapshot s{40, 64.0, 9216.0};
  // A chunk of 1,024 instance rows and one of 256 rows of each of the three indices, and the image.
  EXPECT_EQ(cap.snapshot_bytes(s), 1024.0 * 64 + 3 * 256.0 * 8 + 9216);
  const IterationRecord r = test::cap_model_record(0, 1.0, true);  // the quarter is 458 KB
  ASSERT_TRUE(cap.keep_row(r));
  ASSERT_TRUE(cap.keep_snapshot(r, s));
  EXPECT_EQ(cap.snapshot_bytes(s), 9216.0);             // the rows fit the chunks allocated: the image alone
  const RunFileCap::Snapshot big{1024 * 2, 72.0, 0.0};  // reaches two more chunks (of 72-byte rows)
  EXPECT_EQ(cap.snapshot_bytes(big), 2 * 1024.0 * 72);
}

TEST(RunFileCapSnapshots, TheFirstSnapshotsChunkKeepsTheFileWithinItsCapBeforeAFlush) {
  // A snapshot of 40 instances at 0.5 s, then rows at the tables' prior ratio (what the model
  // takes them to store) with no flush: the file, its chunks whole, must stay within the cap
  // less the room kept for the end. Priced at its rows, it passed the cap by 265 KB (chunks of
  // 4,096 rows) or 69 KB (of 1,024).
  TrackOptions t;
  RunFileCap cap(t, 1, true);
  cap.begin(40e3);
  const RunFileCap::Snapshot s{40, 64.0, 9216.0};
  const double chunks = 1024.0 * 64 + 3 * 256.0 * 8 + 9216;
  double truth = 40e3;
  for (std::int64_t i = 0; i < 100'000; ++i) {
    const IterationRecord r = test::cap_model_record(i, 0.5, i == 0);
    if (!cap.keep_row(r)) continue;
    truth += RunFileCap::table_prior(true) * 57.0;
    if (r.accepted) {
      ASSERT_TRUE(cap.keep_snapshot(r, s));
      truth += chunks;
    }
  }
  EXPECT_LE(truth + test::kCapModelClosing, test::cap_model_allowed(50, 0.5) + RunFileCap::table_prior(true) * 57.0);
  EXPECT_GT(truth + test::kCapModelClosing, test::cap_model_allowed(50, 0.5) - 100.0);  // the rows filled it
}

}  // namespace
}  // namespace lp
