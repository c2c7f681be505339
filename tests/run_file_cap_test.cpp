// Issue 26 item 5: the run file's size cap is a rate from the first second. Rows of a synthetic
// local search (one candidate, z sums near the reference's, an accept every 2,000 iterations)
// are fed at a fixed pace in real time, so that the writer's flushes, which the cap reads the
// file's size from, come when they would in a run.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <vector>

#include "framework/track/hdf5_read.h"
#include "framework/track/hdf5_recorder.h"
#include "framework/track/hdf5_util.h"
#include "tests/support/test_support.h"

namespace lp {
namespace {

using Clock = std::chrono::steady_clock;

struct PacedRun {
  std::int64_t iterations = 0, accepted = 0;
  double wall_s = 0.0;
  std::uintmax_t bytes = 0;
  std::vector<double> iteration;  // the file's /iterations/iteration
  std::vector<double> accepted_rows;
};

// `rate` iterations a second for `seconds` of real time, under a cap of `mb_per_min`.
PacedRun paced_run(double rate, double seconds, double mb_per_min) {
  test::TempDir dir;
  const auto path = dir / "run.h5";
  const double divisor = 65535.0 * (48.0 * 48.0);
  RunMetadata meta;
  meta.candidates = 1;
  meta.z_divisor = divisor;
  TrackOptions track;
  track.mb_per_min = mb_per_min;
  track.pattern_every = 0;
  PacedRun out;
  {
    Hdf5Recorder rec(path, meta, track);
    Pattern p;
    std::int64_t ref = 30'000'000;
    std::uint64_t s = 12345;
    std::vector<double> z(1);
    const auto t0 = Clock::now();
    for (std::int64_t i = 0;; ++i) {
      const double t = std::chrono::duration<double>(Clock::now() - t0).count();
      if (t >= seconds) break;
      if (i > rate * t) {  // ahead of the pace: wait for the clock
        --i;
        continue;
      }
      s = s * 6364136223846793005ull + 1442695040888963407ull;
      const std::int64_t candidate = ref - 400 + static_cast<std::int64_t>((s >> 33) % 40000);
      IterationRecord r;
      r.iteration = i;
      r.evaluations = i + 2;
      r.z_min = r.z_max = z[0] = static_cast<double>(candidate) / divisor;
      r.accepted = i % 2000 == 1999;
      if (r.accepted) ref -= 1000, ++out.accepted;
      r.z_reference = static_cast<double>(ref) / divisor;
      r.wall_s = t;
      r.instances = 40;
      r.z_candidates = z;
      rec.on_iteration(r, p);
      out.iterations = i + 1;
      out.wall_s = t;
    }
    rec.end(RunSummary{}, p);
  }
  out.bytes = std::filesystem::file_size(path);
  h5::Handle file = h5::open_reader(path);
  out.iteration = h5::read_iteration_column(file, "", "iteration");
  out.accepted_rows = h5::read_iteration_column(file, "", "accepted");
  return out;
}

double cap_bytes(double mb_per_min, double wall_s) { return 1e6 * (1.0 + mb_per_min * wall_s / 60.0); }

TEST(RunFileCap, AtOneHundredThousandIterationsASecondEveryIterationIsRecordedWithinTheCap) {
#if defined(__SANITIZE_ADDRESS__)
  // A pace test in real time: under ASan the writer's first flush (file creation, the first
  // compressed chunks) takes long enough that the rows queued before it passed the cap's 1 MB of
  // slack (198,517 of 200,000 rows were kept in a CI run, when they counted uncompressed; at the
  // tables' prior ratio they fill it in about 0.5 s beside this run's candidate rows). What the
  // cap admits without a flush is tested without a clock in run_file_cap_prior_test.cpp.
  GTEST_SKIP() << "real-time pace; not meaningful under a sanitizer";
#endif
  const PacedRun r = paced_run(100'000, 2.0, 50);
  ASSERT_GT(r.iterations, 150'000);  // the pace was held (the loop only waits)
  ASSERT_EQ(static_cast<std::int64_t>(r.iteration.size()), r.iterations);
  for (std::size_t i = 0; i < r.iteration.size(); i += 997) ASSERT_EQ(r.iteration[i], static_cast<double>(i));
  EXPECT_LE(static_cast<double>(r.bytes), cap_bytes(50, r.wall_s));
  EXPECT_LE(static_cast<double>(r.bytes), 12.0 * static_cast<double>(r.iterations));  // compressed: a few bytes a row
}

TEST(RunFileCap, PastTheCapOnlyTheRowsThatCarryTheDescentAreKept) {
  // 300,000 iterations a second for 1.5 s: several MB of rows against a cap of 1 MB + 0.6 MB/min.
  const PacedRun r = paced_run(300'000, 1.5, 0.6);
  ASSERT_GT(r.iterations, 200'000);
  EXPECT_LE(static_cast<double>(r.bytes), cap_bytes(0.6, r.wall_s) + 64e3);  // + the closing attributes
  EXPECT_LT(static_cast<std::int64_t>(r.iteration.size()), r.iterations);
  double accepted = 0;
  for (std::size_t i = 0; i < r.iteration.size(); ++i) {
    accepted += r.accepted_rows[i];
    if (i > 0) {
      ASSERT_GT(r.iteration[i], r.iteration[i - 1]);
    }
  }
  EXPECT_EQ(accepted, static_cast<double>(r.accepted));  // every accept has its row
}

}  // namespace
}  // namespace lp
