// The cap prices a snapshot by the chunks of /references it is the first to reach
// (RunFileCap::snapshot_bytes): what a real file's datasets store must be that sum, or the
// ratio a flush measures for snapshots (stored over priced) is not about 1 and the cap is off.
#include <gtest/gtest.h>

#include "framework/track/hdf5_read.h"
#include "framework/track/hdf5_recorder.h"
#include "framework/track/hdf5_util.h"
#include "tests/support/test_support.h"

namespace lp {
namespace {

double snapshot_chunks_stored(hid_t file) {
  double bytes = 0.0;
  for (const char* name :
       {"/references/instances", "/references/iteration", "/references/first", "/references/count"}) {
    h5::Handle d(H5Dopen2(file, name, H5P_DEFAULT), H5Dclose);
    bytes += static_cast<double>(H5Dget_storage_size(d));
  }
  return bytes;
}

TEST(RunFileSnapshotChunks, WhatTheReferencesStoreIsWhatTheCapPricedThem) {
  // 30 snapshots of 100 instances: 3,000 rows, three chunks of 1,024 rows of 64 bytes, and one
  // chunk of 256 rows of each index (no images: no shapes to draw them with).
  test::TempDir dir;
  const auto path = dir / "run.h5";
  RunMetadata meta;
  meta.candidates = 1;
  TrackOptions track;
  track.pattern_every = 1;
  Pattern p;
  p.instances.resize(100);
  RunFileCap priced_by(track, 1, false);
  double priced = 0.0;
  {
    Hdf5Recorder rec(path, meta, track);
    for (std::int64_t i = 0; i < 30; ++i) {
      IterationRecord r;
      r.iteration = i;
      r.accepted = true;
      r.instances = 100;
      r.wall_s = 1.0;
      rec.on_iteration(r, p);
      const RunFileCap::Snapshot s{100, 64.0, 0.0};
      priced += priced_by.snapshot_bytes(s);
      ASSERT_TRUE(priced_by.keep_row(r));
      ASSERT_TRUE(priced_by.keep_snapshot(r, s));
    }
    rec.end(RunSummary{}, p);
  }
  h5::Handle file = h5::open_reader(path);
  ASSERT_EQ(h5::read_iteration_column(file, "", "iteration").size(), 30u);
  h5::Handle it(H5Dopen2(file, "/references/iteration", H5P_DEFAULT), H5Dclose);
  h5::Handle space(H5Dget_space(it), H5Sclose);
  ASSERT_EQ(H5Sget_simple_extent_npoints(space), 30);  // every snapshot was kept
  EXPECT_EQ(priced, 3 * 1024.0 * 64 + 3 * 256.0 * 8);
  EXPECT_EQ(snapshot_chunks_stored(file), priced);
}

}  // namespace
}  // namespace lp
