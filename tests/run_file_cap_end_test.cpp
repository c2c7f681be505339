// The room the run file's cap keeps for the run's end (framework/track/run_file_cap.h) covers
// what the end writes: /pattern/final is stored in uncompressed chunks of 1,024 rows, allocated
// whole, of 72-byte rows when the instances carry ids. Counted at 64 bytes an instance and no
// rounding, a run of 100,000 instances that filled its cap ended about 0.7 MB past it.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "framework/track/hdf5_read.h"
#include "framework/track/hdf5_recorder.h"
#include "framework/track/run_pattern.h"
#include "tests/support/test_support.h"

namespace lp {
namespace {

// Wall time and cap: the file may hold 1 MB + 50 MB/min x 8.4 s = 8 MB, of which the end of a
// run of 100,000 instances with ids takes 7.2 MB: the rows have little room, and are written in
// a few batches, so that the copies of partial chunks each flush leaves (the file never reuses
// freed space) stay few, whatever the load.
constexpr double kEndWallS = 8.4, kEndMbPerMin = 50.0;
constexpr int kEndColumns = 8;

struct EndedRun {
  std::uintmax_t bytes = 0;
  std::size_t rows = 0, fed = 0, final_rows = 0;
};

// Rows of extra columns of random bits (they do not compress: the cap prices them exactly)
// until well past the cap, then the end with a pattern of `instances` instances with ids.
EndedRun run_to_the_cap_and_end(std::int64_t instances) {
  test::TempDir dir;
  const auto path = dir / "run.h5";
  RunMetadata meta;
  meta.candidates = 1;
  meta.z_divisor = 65535.0 * 2304.0;
  meta.width = meta.height = 48;
  meta.has_ids = true;
  meta.config_json = "{}";
  meta.shapes = {"builtin:circle"};
  for (int c = 0; c < kEndColumns; ++c) meta.layout.columns.push_back("noise" + std::to_string(c));
  TrackOptions track;
  track.mb_per_min = kEndMbPerMin;
  track.pattern_every = 0;
  Pattern best;
  best.width = best.height = 48;
  best.has_ids = true;
  best.instances.resize(static_cast<std::size_t>(instances));
  for (std::size_t i = 0; i < best.instances.size(); ++i) {
    best.instances[i].id = i;
    best.instances[i].x = static_cast<double>(i % 48);
    best.instances[i].scale = 1.0;
  }
  EndedRun out;
  {
    Hdf5Recorder rec(path, meta, track);
    std::vector<double> columns(kEndColumns);
    std::uint64_t s = 99;
    for (std::int64_t i = 0; i < 40'000; ++i) {
      for (double& v : columns) {
        s = s * 6364136223846793005ull + 1442695040888963407ull;
        const std::uint64_t bits = (s >> 12) | 0x3ff0000000000000ull;  // a random double in [1, 2)
        std::memcpy(&v, &bits, sizeof v);
      }
      IterationRecord r;
      r.iteration = i;
      r.evaluations = i + 1;
      r.z_min = r.z_max = r.z_reference = 0.25;
      r.wall_s = kEndWallS;
      r.instances = static_cast<std::int32_t>(instances);
      r.columns = columns;
      rec.on_iteration(r, best);
      ++out.fed;
    }
    rec.end(RunSummary{}, best);
  }
  out.bytes = std::filesystem::file_size(path);
  h5::Handle file = h5::open_reader(path);
  out.rows = h5::read_iteration_column(file, "", "iteration").size();
  out.final_rows = load_run_pattern(path).instances.size();
  return out;
}

TEST(RunFileCapEnd, ARunOfAHundredThousandInstancesWithIdsEndsWithinItsCap) {
  const EndedRun r = run_to_the_cap_and_end(100'000);
  ASSERT_LT(r.rows, r.fed);  // the rows reached the cap: the end had only the room kept for it
  ASSERT_GT(r.rows, 1000u);
  EXPECT_EQ(r.final_rows, 100'000u);
  EXPECT_LE(static_cast<double>(r.bytes), 1e6 * (1.0 + kEndMbPerMin * kEndWallS / 60.0));
}

}  // namespace
}  // namespace lp
