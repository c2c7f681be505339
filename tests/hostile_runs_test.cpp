// Issue #18, points 6 to 9: a run file that stops being writable stops the run within a second
// with one line (it printed 9,586 to 27,085 lines of HDF5 diagnostics and ran on to its time
// limit); sweep names stay inside the sweep folder; paths handed to ffmpeg never read as options;
// fuzzy C-means hears the interrupt.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <hdf5.h>
#include <tbb/global_control.h>
#include <signal.h>
#include <sys/wait.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <sstream>
#include <thread>

#include "framework/animate/fuzzy_cmeans.h"
#include "framework/core/rng.h"
#include "framework/image/image.h"
#include "framework/image/image_io.h"
#include "framework/pattern/pattern_io.h"
#include "framework/track/hdf5_read.h"
#include "framework/track/hdf5_util.h"
#include "tests/support/hostile.h"
#include "tests/support/random_pattern.h"
#include "tests/support/sanitizers.h"

namespace lp {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using ::testing::HasSubstr;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::vector<double> column(hid_t file, const char* name) {
  h5::Handle ds(H5Dopen2(file, name, H5P_DEFAULT), H5Dclose);
  if (ds.get() < 0) return {};
  h5::Handle space(H5Dget_space(ds), H5Sclose);
  hsize_t n = 0;
  H5Sget_simple_extent_dims(space, &n, nullptr);
  std::vector<double> v(n);
  if (n > 0 && H5Dread(ds, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0) return {};
  return v;
}

TEST(HostileRunFile, AFullDiskStopsTheRunWithinASecondWithOneLine) {
  test::TempDir dir;
  Image guide(96, 96, 1);
  for (int y = 0; y < 96; ++y)
    for (int x = 0; x < 96; ++x)
      guide.row(y)[x] = static_cast<float>(std::exp(-((x - 40.0) * (x - 40.0) + (y - 50.0) * (y - 50.0)) / 800));
  write_image(dir / "guide.png", guide);
  // A reference image of 512x512 at every accepted iteration: the file grows fast; no convergence
  // rule, so the run cannot end by itself before the file is full. mean_abs, which accepts fewer
  // iterations than density, so the first flush comes before the limit.
  test::write_text(
      dir / "c.json",
      R"({"objective": {"type": "mean_abs"}, "track": {"preview": false, "pattern_every": 1, "reference_images": 512},
                       "stop": {"converge": false}})");
  const fs::path run = dir / "run.h5";
  // Under a 4 MiB file-size limit (sh counts 512-byte blocks; SIGXFSZ ignored, so a write fails
  // with EFBIG), the run file is created and grows for a while, then cannot grow: like a disk
  // filling up mid-run.
  const auto t0 = Clock::now();
  const test::CliResult r = test::run_program(
      "/bin/sh", {"-c", "ulimit -f 8192 && trap '' XFSZ && exec \"$0\" \"$@\"", LIGHTPLAN_BINARY, "optimize",
                  (dir / "c.json").string(), "--guide", (dir / "guide.png").string(), "--shapes", "builtin:circle",
                  "--threads", "1", "--quiet", "--max-seconds", "240", "-o", run.string()});
  const double took = since(t0);
  test::expect_error(r, 1,
                     run.string() + ": cannot write: HDF5: cannot reserve space for the run file (File too large)", "");
  ASSERT_TRUE(fs::exists(run));
  // Filling the 4 MiB takes ~5 s in Release and ~40 s under AddressSanitizer on a loaded machine; a
  // run that went on after its file failed would take its whole 240 s.
  EXPECT_LT(took, 180.0) << "the run went on after its file failed";
  // The file opens and holds every row up to its last good flush, each table as long as the others.
  h5::silence_errors();
  h5::Handle file(H5Fopen(run.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, H5P_DEFAULT), H5Fclose);
  ASSERT_GE(file.get(), 0) << "the run file does not open after the failure";
  // Every table cut to the rows /iterations/committed names, as every reader takes them.
  const auto wall = h5::read_iteration_column(file, "", "wall_s"), zmin = h5::read_iteration_column(file, "", "z_min");
  ASSERT_GE(wall.size(), 1u) << "the failure came before the first flush: raise the limit";
  EXPECT_EQ(zmin.size(), wall.size());
  EXPECT_EQ(static_cast<std::int64_t>(wall.size()), h5::committed_iterations(file, ""));
  for (std::size_t i = 1; i < wall.size(); ++i) EXPECT_GE(wall[i], wall[i - 1]);
  // From the last flushed row to the exit: the writer's next flush (1 s) fails, the run stops at
  // its next iteration; the start-up before the first row counts too. Loaded machines: 3 s more.
  EXPECT_LT(took - wall.back(), 5.0) << "last row at " << wall.back() << " s, exit after " << took << " s";
}

TEST(HostileRunFile, AFileSizeLimitIsAnOutputErrorNotASignal) {
  // Issue #29, item 5: under `ulimit -f` alone SIGXFSZ killed the run (rc 153, no message) and
  // left it marked running with no rows. The same limit as above, the signal left as it comes;
  // no convergence rule, or a uniform grey converges before the file is full (seen under ASan).
  test::TempDir dir;
  write_image(dir / "guide.png", Image(96, 96, 1, 0.5f));
  test::write_text(
      dir / "c.json",
      R"({"objective": {"type": "mean_abs"}, "track": {"preview": false, "pattern_every": 1, "reference_images": 512},
                                        "stop": {"converge": false}})");
  const fs::path run = dir / "run.h5";
  const test::CliResult r = test::run_program(
      "/bin/sh", {"-c", "ulimit -f 8192 && trap - XFSZ && exec \"$0\" \"$@\"", LIGHTPLAN_BINARY, "optimize",
                  (dir / "c.json").string(), "--guide", (dir / "guide.png").string(), "--shapes", "builtin:circle",
                  "--threads", "1", "--quiet", "--max-seconds", "240", "-o", run.string()});
  test::expect_error(r, 1, run.string() + ": cannot write: ", "File too large");
  h5::silence_errors();
  h5::Handle file(H5Fopen(run.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, H5P_DEFAULT), H5Fclose);
  ASSERT_GE(file.get(), 0) << "the run file does not open after the failure";
  EXPECT_GE(column(file, "/iterations/wall_s").size(), 1u) << "no rows: the failure came before the first flush";
}

TEST(HostileSweep, NamesThatLeaveTheSweepFolderAreRefused) {
  test::TempDir dir;
  write_image(dir / "guide.png", Image(16, 16, 1, 0.5f));
  fs::create_directories(dir / "a" / "b" / "c");
  for (const std::string& name :
       std::vector<std::string>{"../../../x", "/tmp/x", "..", ".hidden", "-o", "a/b", std::string("x\0y", 3), ""}) {
    SCOPED_TRACE(name);
    test::write_text(dir / "exp.json", R"({"guide": "guide.png", "grid": {"strategy.lambda_cre": [0.2]}, "name": )" +
                                           nlohmann::json(name).dump() + "}");
    const test::Snapshot before = test::snapshot(dir.path());
    const test::CliResult r = test::run_cli({"sweep", (dir / "exp.json").string(), "--list"}, dir / "a" / "b" / "c");
    if (name.find('\0') != std::string::npos)  // no JSON string may hold a NUL (issue 29, item 18)
      test::expect_error(r, 2, (dir / "exp.json").string() + ": /name: ", "a string with a NUL character");
    else test::expect_error(r, 2, (dir / "exp.json").string() + ": /name = ", "must be a plain folder name");
    EXPECT_THAT(test::changes(before, test::snapshot(dir.path())), ::testing::IsEmpty());
  }
  // The default name is the file's stem, held to the same rule: "...json" has the stem "..".
  test::write_text(dir / "...json", R"({"guide": "guide.png", "grid": {"strategy.lambda_cre": [0.2]}})");
  test::expect_error(test::run_cli({"sweep", (dir / "...json").string(), "--list"}, dir / "a"), 2,
                     (dir / "...json").string(),
                     "the file's stem (the default name) = \"..\": must be a plain folder name");
  EXPECT_FALSE(fs::exists(dir / "sweeps"));
}

TEST(HostileFfmpeg, AVideoPathStartingWithADashIsNeverAnOption) {
  test::TempDir dir;
  save_pattern(dir / "p.json", test::random_pattern(32, 24, 5, 4, 8, 1));
  test::write_text(dir / "a.json", "{}");
  // Records its arguments, then writes what it was asked to, as the file protocol names it.
  test::write_text(dir / "ffmpeg",
                   "#!/bin/sh\nfor a; do echo \"$a\" >> \"$(dirname \"$0\")/args\"; last=$a; done\n"
                   "cat > /dev/null\necho video > \"${last#file:}\"\n");
  fs::permissions(dir / "ffmpeg", fs::perms::owner_all);
  const test::CliResult r = test::run_cli({"animate", "p.json", "a.json", "--frames", "2", "-o", "frames", "--video",
                                           "-x.mp4", "--ffmpeg", (dir / "ffmpeg").string()},
                                          dir.path());
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(test::read_text(dir / "-x.mp4"), "video\n");
  std::istringstream args(test::read_text(dir / "args"));
  std::vector<std::string> list;
  for (std::string a; std::getline(args, a);) list.push_back(a);
  ASSERT_FALSE(list.empty());
  EXPECT_EQ(list.back().rfind("file:" + (dir / "-x.mp4.tmp-").string(), 0), 0u) << list.back();
  // The command printed for rebuilding the video names it so too.
  EXPECT_THAT(r.out, HasSubstr(" ./-x.mp4"));
}

// ---- fuzzy C-means ----

std::vector<std::array<double, 2>> scattered(std::size_t n, std::uint64_t seed) {
  Stream s(seed, 0, 0, Purpose::Test);
  std::vector<std::array<double, 2>> pts(n);
  for (auto& p : pts) p = {1920 * s.uniform(), 1080 * s.uniform()};
  return pts;
}

double cost(const std::vector<std::array<double, 2>>& pts, const FuzzyCMeansResult& r, double m) {
  double j = 0;
  for (std::size_t i = 0; i < pts.size(); ++i)
    for (int c = 0; c < r.clusters; ++c) {
      const double dx = pts[i][0] - r.centres[c][0], dy = pts[i][1] - r.centres[c][1];
      j += std::pow(r.at(i, c), m) * (dx * dx + dy * dy);
    }
  return j;
}

TEST(HostileFuzzyCMeans, TheInterruptStopsItWithinASecond) {
  const auto pts = scattered(100000, 3);
  std::atomic<bool> stop{false};
  FuzzyCMeansOptions o;
  o.clusters = 158;  // the groups of 100,000 instances
  o.sample = 0;      // every point: the slow way it was
  o.max_iterations = 200;
  o.tolerance = 1e-9;
  // What one iteration costs here and now (seeding, the first memberships and one update): the
  // interrupted run may finish the iteration it is in, so it is bounded by this, not by a
  // wall-clock figure a loaded machine would break.
  FuzzyCMeansOptions one = o;
  one.max_iterations = 1;
  one.stop = nullptr;
  const auto t_one = Clock::now();
  (void)fuzzy_cmeans(pts, one);
  const double one_iteration = since(t_one);
  o.stop = &stop;
  std::thread signal([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    stop = true;
  });
  const auto t0 = Clock::now();
  const FuzzyCMeansResult r = fuzzy_cmeans(pts, o);
  const double took = since(t0);
  signal.join();
  EXPECT_TRUE(r.stopped);
  EXPECT_FALSE(r.converged);
  EXPECT_LT(took, 0.3 + 2 * one_iteration + 0.5);  // the flag at 0.3 s, then at most the iteration it is in
  EXPECT_LT(r.iterations, o.max_iterations);
  EXPECT_EQ(r.membership.size(), pts.size() * r.clusters);
  for (std::size_t i = 0; i < pts.size(); i += 997) {
    double sum = 0;
    for (int c = 0; c < r.clusters; ++c) sum += r.at(i, c);
    EXPECT_NEAR(sum, 1.0, 1e-9);
  }
}

TEST(HostileFuzzyCMeans, FittingOnASampleCostsAtMostAFewPercent) {
  LIGHTPLAN_SCALE_TEST_NOT_UNDER_SANITIZERS("fitting quality of 20,000 points");
  // 20,000 points in 71 groups: the centres fitted on 4,096 of them, judged on all of them by
  // the objective fuzzy C-means minimizes, against the centres fitted on all of them.
  const auto pts = scattered(20000, 5);
  FuzzyCMeansOptions o;
  o.clusters = 71;
  o.tolerance = 1e-5;
  o.max_iterations = 200;
  o.stop = nullptr;
  o.sample = 0;
  const FuzzyCMeansResult full = fuzzy_cmeans(pts, o);
  o.sample = 4096;
  const FuzzyCMeansResult part = fuzzy_cmeans(pts, o);
  ASSERT_EQ(part.membership.size(), pts.size() * 71);
  EXPECT_LT(cost(pts, part, 2.0), 1.03 * cost(pts, full, 2.0));
  // The same seed, the same sample: bit for bit.
  const FuzzyCMeansResult again = fuzzy_cmeans(pts, o);
  EXPECT_EQ(again.membership, part.membership);
}

TEST(HostileFuzzyCMeans, SameSeedSameBitsAtOneAndTwoThreads) {
  LIGHTPLAN_SCALE_TEST_NOT_UNDER_SANITIZERS("bit identity of 20,000 points at 1 and 2 threads");
  // 20,000 points: 40 blocks of the parallel updates, on all points and on a sample.
  const auto pts = scattered(20000, 11);
  for (const std::size_t sample : {std::size_t{0}, std::size_t{4096}}) {
    FuzzyCMeansOptions o;
    o.clusters = 71;
    o.max_iterations = 40;
    o.stop = nullptr;
    o.sample = sample;
    auto run = [&](std::size_t threads) {
      tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
      return fuzzy_cmeans(pts, o);
    };
    const FuzzyCMeansResult one = run(1), two = run(2);
    EXPECT_EQ(one.iterations, two.iterations);
    EXPECT_EQ(one.centres, two.centres) << "sample " << sample;
    EXPECT_EQ(one.membership, two.membership) << "sample " << sample;
  }
}

TEST(HostileAnimate, SigtermDuringTheSetUpOfAHundredThousandInstancesEndsItAtOnce) {
  LIGHTPLAN_SCALE_TEST_NOT_UNDER_SANITIZERS("reaction time with 100,000 instances");
  test::TempDir dir;
  save_pattern(dir / "p.json", test::random_pattern(1920, 1080, 100000, 3, 10, 7));
  test::write_text(dir / "a.json", "{}");
  const pid_t pid = test::spawn_cli({"animate", (dir / "p.json").string(), (dir / "a.json").string(), "--frames", "100",
                                     "-o", (dir / "frames").string(), "--threads", "2"},
                                    dir / "log");
  ASSERT_GT(pid, 0);
  // Wait for the stop handler (SigCgt bit 15), then signal: set-up is under way.
  const auto t0 = Clock::now();
  auto handles_sigterm = [&] {
    std::ifstream status("/proc/" + std::to_string(pid) + "/status");
    for (std::string line; std::getline(status, line);)
      if (line.rfind("SigCgt:", 0) == 0) return (std::stoull(line.substr(7), nullptr, 16) >> (SIGTERM - 1)) & 1;
    return 0ull;
  };
  while (!handles_sigterm() && since(t0) < 60) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  ASSERT_TRUE(handles_sigterm()) << test::read_text(dir / "log");
  ::kill(pid, SIGTERM);
  const auto t1 = Clock::now();
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_LT(since(t1), 3.0) << test::read_text(dir / "log");
  ASSERT_TRUE(WIFEXITED(status)) << test::read_text(dir / "log");
  EXPECT_EQ(WEXITSTATUS(status), 0) << test::read_text(dir / "log");
  EXPECT_THAT(test::read_text(dir / "log"), HasSubstr("stopped after"));
}

}  // namespace
}  // namespace lp
