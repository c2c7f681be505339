// The run file's cap after a flush (framework/track/run_file_cap.h) prices each kind of bytes
// by the ratio that flush measured for it: the rows of every iteration deflate to about a
// quarter, snapshots hardly at all. One ratio for the whole file priced the rows by the
// snapshots (dropping rows the file had room for) and snapshots by the rows, and a snapshot
// was admitted at its uncompressed size whatever a flush had measured. No clock: the records'
// wall_s and the flushes the tests tell the cap of are all it judges by.
#include <gtest/gtest.h>

#include <cmath>

#include "framework/track/run_file_cap.h"
#include "tests/support/run_file_cap_model.h"

namespace lp {
namespace {

// 1,000 rows (57 bytes each) and `snapshots` snapshots of `snapshot` bytes queued at wall_s 0,
// then a flush finding the rows stored at `row_ratio` and the snapshots at `snapshot_ratio`,
// and `overhead` more bytes of file growth than the datasets store.
void cap_kinds_first_flush(RunFileCap& cap, int snapshots, double snapshot, double row_ratio, double snapshot_ratio,
                           double overhead = 0.0) {
  cap.begin(0.0);
  for (std::int64_t i = 0; i < 1000; ++i) ASSERT_TRUE(cap.keep_row(test::cap_model_record(i, 0.0)));
  for (int s = 0; s < snapshots; ++s) ASSERT_TRUE(cap.keep_snapshot(test::cap_model_record(999, 0.0, true), snapshot));
  const RunFileCap::ByKind raw = {57e3, 0.0, snapshots * snapshot};
  const RunFileCap::ByKind stored = {row_ratio * raw[0], 0.0, snapshot_ratio * raw[2]};
  cap.flushed(stored[0] + stored[2] + overhead, raw, stored);
}

TEST(RunFileCapKinds, RowsAfterAFlushArePricedAtTheirOwnRatioNotTheSnapshots) {
  // Rows stored at 0.25, 200 KB of snapshots at 1: the file's one ratio was 0.83, which let
  // 13,900 rows into the room of 1.01 MB (0.6 MB/min at 1 s) less the file and the end's 134 KB.
  TrackOptions t;
  t.mb_per_min = 0.6;
  RunFileCap cap(t, 1, true);
  cap_kinds_first_flush(cap, 20, 10e3, 0.25, 1.0);
  std::int64_t kept = 0;
  for (std::int64_t i = 1000; i < 200'000; ++i) kept += cap.keep_row(test::cap_model_record(i, 1.0)) ? 1 : 0;
  const double room = test::cap_model_allowed(0.6, 1.0) - (0.25 * 57e3 + 200e3) - test::kCapModelClosing;
  EXPECT_NEAR(static_cast<double>(kept), room / (0.25 * 57.0), 2.0);
}

TEST(RunFileCapKinds, SnapshotsAfterAFlushArePricedAtTheirOwnRatio) {
  // Snapshots measured at 0.5: their share of the cap (a quarter of 1.1 MB at 1 s under 6 MB/min,
  // 275 KB of file) holds 55 of 10 KB, the 2 flushed among them; counted uncompressed, 27.
  TrackOptions t;
  t.mb_per_min = 6;
  RunFileCap cap(t, 1, true);
  cap_kinds_first_flush(cap, 2, 10e3, 0.25, 0.5);
  int kept = 0;
  for (;;) {  // as the recorder asks: the iteration's row first
    const IterationRecord r = test::cap_model_record(1000 + kept, 1.0, true);
    ASSERT_TRUE(cap.keep_row(r));
    if (kept == 1000 || !cap.keep_snapshot(r, 10e3)) break;
    ++kept;
  }
  EXPECT_EQ(kept + 2, static_cast<int>(std::floor(test::cap_model_allowed(6, 1.0, 0.25) / 5e3)));
}

TEST(RunFileCapKinds, TheFilesGrowthBeyondItsDatasetsIsSharedAmongTheKinds) {
  // The datasets store 14,250 bytes of rows, the file grew by twice that (metadata, the copies
  // of rewritten chunks): rows cost 0.5 x 57 bytes from there, not 0.25 x 57.
  TrackOptions t;
  t.mb_per_min = 0.6;
  RunFileCap cap(t, 1, true);
  cap_kinds_first_flush(cap, 0, 0.0, 0.25, 1.0, 0.25 * 57e3);
  std::int64_t kept = 0;
  for (std::int64_t i = 1000; i < 200'000; ++i) kept += cap.keep_row(test::cap_model_record(i, 1.0)) ? 1 : 0;
  const double room = test::cap_model_allowed(0.6, 1.0) - 0.5 * 57e3 - test::kCapModelClosing;
  EXPECT_NEAR(static_cast<double>(kept), room / (0.5 * 57.0), 2.0);
}

// A model of the file: rows store at 0.25, candidate rows at 0.9, snapshots at 1.0, flushed
// every 2,000 iterations of 10,000 a second, an accept (and a snapshot of 200 KB) every 50; the
// cap must hold at every iteration, judged by the model's true size.
TEST(RunFileCapKinds, TheCapHoldsWithEachKindAtItsOwnRatio) {
  TrackOptions t;  // 50 MB/min, 1 MB of slack
  t.candidates_mb_per_min = 6;
  RunFileCap cap(t, 16, true);
  cap.begin(40e3);
  const std::vector<double> z(16, 0.5);
  RunFileCap::ByKind queued{}, flushed_raw{};
  auto truth = [](const RunFileCap::ByKind& raw) { return 40e3 + 0.25 * raw[0] + 0.9 * raw[1] + 1.0 * raw[2]; };
  std::int64_t rows = 0, snapshots = 0;
  double carried = 0.0;
  for (std::int64_t i = 0; i < 400'000; ++i) {
    IterationRecord r = test::cap_model_record(i, static_cast<double>(i) / 1e4, i % 50 == 49);
    r.z_candidates = z;
    if (!cap.keep_row(r)) continue;
    ++rows;
    queued[0] += RunFileCap::raw_row_bytes(r);
    if (cap.keep_candidates(r)) queued[1] += RunFileCap::raw_candidate_bytes(16);
    if (r.accepted && cap.keep_snapshot(r, 200e3)) queued[2] += 200e3, ++snapshots;
    if (r.accepted) carried += 0.25 * 57.0;  // a row that carries the descent is kept past the cap
    ASSERT_LE(truth(queued) + test::kCapModelClosing, test::cap_model_allowed(50, r.wall_s) + carried)
        << "iteration " << i;
    if (i % 2000 == 1999) {
      flushed_raw = queued;
      const RunFileCap::ByKind stored = {0.25 * queued[0], 0.9 * queued[1], queued[2]};
      cap.flushed(truth(queued), flushed_raw, stored);
    }
  }
  EXPECT_GT(rows, 390'000);  // the rows come first: few dropped
  EXPECT_GT(snapshots, 20);  // and the snapshots had their share
}

}  // namespace
}  // namespace lp
