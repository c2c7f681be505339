// Issue #9, "Faults": a SIGKILLed optimize leaves a readable run file with every flushed row, and an
// output that fails while being written is an error that leaves the previous good file in place.
// The tmpfs cases need root and a kernel that lets the test mount; elsewhere they skip, visibly.
#include <gtest/gtest.h>

#include <hdf5.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <thread>

#include "framework/image/image.h"
#include "framework/image/image_io.h"
#include "framework/pattern/pattern_io.h"
#include "framework/post/video_writer.h"
#include "framework/track/hdf5_read.h"
#include "framework/track/hdf5_util.h"
#include "tests/support/hostile.h"
#include "tests/support/random_pattern.h"
#include "tests/support/test_support.h"
#include "tests/support/sanitizers.h"

namespace lp {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using h5::Handle;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

template <class T>
std::vector<T> read_column(hid_t file, const char* name, hid_t type) {
  Handle ds(H5Dopen2(file, name, H5P_DEFAULT), H5Dclose);
  if (ds.get() < 0) return {};
  Handle space(H5Dget_space(ds), H5Sclose);
  hsize_t n = 0;
  H5Sget_simple_extent_dims(space, &n, nullptr);
  std::vector<T> v(n);
  if (n > 0 && H5Dread(ds, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0) return {};
  return v;
}

// One killed run: `elapsed` is the time from the file's appearance (the run begins just before) to
// the kill, so rows must reach back to elapsed - flush interval (1 s) - slack for a loaded machine.
void check_killed_file(const fs::path& path, double elapsed, const std::string& log) {
  SCOPED_TRACE(path.string() + " killed " + std::to_string(elapsed) + " s after it appeared; log: " + log);
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, H5P_DEFAULT), H5Fclose);
  ASSERT_GE(file.get(), 0) << "the killed run's file does not open";
  // Compressed tables may reach the disk at different lengths; /iterations/committed names the
  // rows every one of them holds (schema 4), and the readers take that many.
  const auto committed = read_column<std::int64_t>(file, "/iterations/committed", H5T_NATIVE_INT64);
  ASSERT_EQ(committed.size(), 2u);
  const auto rows = static_cast<std::size_t>(committed[0]);
  for (const char* name :
       {"/iterations/z_min_sum", "/iterations/z_max_sum", "/iterations/z_reference_sum", "/iterations/accepted",
        "/iterations/instances", "/iterations/evaluations", "/iterations/wall_s", "/iterations/stage"}) {
    Handle ds(H5Dopen2(file, name, H5P_DEFAULT), H5Dclose);
    ASSERT_GE(ds.get(), 0) << name;
    Handle space(H5Dget_space(ds), H5Sclose);
    hsize_t d[2] = {0, 0};
    H5Sget_simple_extent_dims(space, d, nullptr);
    EXPECT_GE(d[0], rows) << name;
  }
  std::vector<std::vector<double>> columns;
  for (const char* name : {"z_min", "z_max", "z_reference", "evaluations", "wall_s", "accepted", "instances"}) {
    ASSERT_NO_THROW(columns.push_back(h5::read_iteration_column(file, "", name))) << name;
    EXPECT_EQ(columns.back().size(), rows) << name;  // every committed row reads, in every column
  }
  // The candidate table keeps the rows /iterations/candidate_iteration names (a capped subset).
  {
    const auto kept_rows = static_cast<std::size_t>(committed[1]);
    Handle zc(H5Dopen2(file, "/iterations/z_candidates_sum", H5P_DEFAULT), H5Dclose);
    ASSERT_GE(zc.get(), 0);
    Handle space(H5Dget_space(zc), H5Sclose);
    hsize_t d[2] = {0, 0};
    H5Sget_simple_extent_dims(space, d, nullptr);
    auto kept = read_column<std::int64_t>(file, "/iterations/candidate_iteration", H5T_NATIVE_INT64);
    EXPECT_GE(d[0], kept_rows);
    ASSERT_GE(kept.size(), kept_rows);
    kept.resize(kept_rows);
    EXPECT_LE(kept.size(), rows);
    const auto iteration = h5::read_iteration_column(file, "", "iteration");
    ASSERT_EQ(iteration.size(), rows);
    for (std::size_t j = 0; j < kept.size(); ++j) {
      EXPECT_LE(kept[j], rows ? iteration.back() : -1) << "candidate row " << j;
      if (j > 0) {
        EXPECT_GT(kept[j], kept[j - 1]) << "candidate row " << j;
      }
    }
  }
  const auto& zmin = columns[0];
  const auto& zmax = columns[1];
  const auto& evals = columns[3];
  const auto& wall = columns[4];
  for (std::size_t i = 0; i < rows; ++i) {
    EXPECT_LE(zmin[i], zmax[i]) << "row " << i;
    EXPECT_TRUE(std::isfinite(zmin[i]) && std::isfinite(wall[i])) << "row " << i;
    EXPECT_GT(zmin[i], 0.0) << "row " << i;  // a row of fill values would read 0
    if (i > 0) {
      EXPECT_GT(evals[i], evals[i - 1]) << "row " << i;
      EXPECT_GE(wall[i], wall[i - 1]) << "row " << i;
    }
  }
  constexpr double kFlush = 1.0, kSlack = 1.0;
  const double must_cover = elapsed - kFlush - kSlack;
  if (must_cover > 0) {
    ASSERT_GE(rows, 1u) << "nothing flushed although the run went on for " << elapsed << " s";
    EXPECT_GE(wall.back(), must_cover) << "rows older than the last flush are missing";
  }
}

TEST(FaultKill, SigkillAtTwentyMomentsLeavesReadableFilesWithEveryFlushedRow) {
  LIGHTPLAN_SCALE_TEST_NOT_UNDER_SANITIZERS("twenty killed runs");
  test::TempDir dir;
  Image guide(96, 96, 1);
  for (int y = 0; y < 96; ++y)
    for (int x = 0; x < 96; ++x) {
      const double dx = x - 40.0, dy = y - 50.0;
      guide.row(y)[x] = static_cast<float>(std::exp(-(dx * dx + dy * dy) / (2 * 20.0 * 20.0)));
    }
  write_image(dir / "guide.png", guide);
  // Without the convergence rule, so that no run ends by itself before its kill comes.
  test::write_text(dir / "config.json", R"({"stop": {"converge": false}})");
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);

  // Deterministic moments spread over 0.2-3 s (a fixed LCG, so a failure reruns the same kill).
  std::vector<double> moments;
  std::uint64_t s = 0x9e3779b97f4a7c15ull;
  for (int i = 0; i < 20; ++i) {
    s = s * 6364136223846793005ull + 1442695040888963407ull;
    moments.push_back(0.2 + 2.8 * static_cast<double>(s >> 11) / static_cast<double>(1ull << 53));
  }
  const auto t_test = Clock::now();
  // Two runs at a time bounds the test to about a minute on two cores.
  for (int pair = 0; pair < 10; ++pair) {
    struct Run {
      fs::path out, log;
      pid_t pid = -1;
      double delay = 0, elapsed = -1;
      Clock::time_point appeared;
      bool killed = false;
    };
    Run runs[2];
    for (int k = 0; k < 2; ++k) {
      Run& r = runs[k];
      const int i = pair * 2 + k;
      r.out = dir / ("run" + std::to_string(i) + ".h5");
      r.log = dir / ("log" + std::to_string(i) + ".txt");
      r.delay = moments[i];
      r.pid = test::spawn_cli({"optimize", (dir / "config.json").string(), "--guide", (dir / "guide.png").string(),
                               "--shapes", "builtin:circle", "builtin:square", "--quiet", "--threads", "1",
                               "--max-seconds", "30", "-o", r.out.string()},
                              r.log);
      ASSERT_GT(r.pid, 0);
    }
    const auto t0 = Clock::now();
    bool seen[2] = {false, false};
    while (!(runs[0].killed && runs[1].killed)) {
      for (int k = 0; k < 2; ++k) {
        Run& r = runs[k];
        if (r.killed) continue;
        std::error_code ec;
        if (!seen[k] && fs::exists(r.out, ec)) {
          seen[k] = true;
          r.appeared = Clock::now();
        }
        if (seen[k] && since(r.appeared) >= r.delay) {
          ::kill(r.pid, SIGKILL);
          r.elapsed = since(r.appeared);
          r.killed = true;
        }
        if (!seen[k] && since(t0) > 20) {
          ::kill(r.pid, SIGKILL);
          r.killed = true;
        }
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    for (Run& r : runs) {
      int status = 0;
      ::waitpid(r.pid, &status, 0);
      ASSERT_TRUE(WIFSIGNALED(status)) << "the run ended before the kill: " << test::read_text(r.log);
      ASSERT_GE(r.elapsed, 0) << "no run file within 20 s: " << test::read_text(r.log);
      check_killed_file(r.out, r.elapsed, test::read_text(r.log));
    }
  }
  EXPECT_LT(since(t_test), 120.0);
}

// ---- outputs that fail while being written ----

using test::TmpfsMount;

class FaultOutput : public ::testing::Test {
 protected:
  void SetUp() override {
    save_pattern(dir / "p.json", test::random_pattern(64, 48, 12, 6, 14, 3));
    test::write_text(dir / "c.json", R"({"seed": 3, "frames": {"start_number": 0, "preset": "ultrafast"}})");
  }
  test::CliResult animate(const std::vector<std::string>& extra) {
    std::vector<std::string> a = {"animate", (dir / "p.json").string(), (dir / "c.json").string(), "--force"};
    a.insert(a.end(), extra.begin(), extra.end());
    return test::run_cli(a);
  }
  // Exit code 1 (an output error is not bad input) and exactly one lightplan error line (ffmpeg
  // may add its own lines above it: it shares our stderr, at -loglevel error), which names a file
  // starting with `file` and says why it cannot be written, never "internal error".
  static void expect_output_error(const test::CliResult& r, const std::string& file, const std::string& reason) {
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_EQ(r.err.find("internal error"), std::string::npos) << r.err;
    std::size_t ours = 0, start = 0;
    while (start < r.err.size()) {
      const std::size_t end = std::min(r.err.find('\n', start), r.err.size());
      const std::string line = r.err.substr(start, end - start);
      if (line.rfind("lightplan: error: ", 0) == 0) {
        ++ours;
        EXPECT_EQ(line.rfind("lightplan: error: " + file, 0), 0u) << line;
        EXPECT_NE(line.find(": cannot write: " + reason), std::string::npos) << line;
      }
      start = end + 1;
    }
    EXPECT_EQ(ours, 1u) << r.err;
  }
  static void expect_no_temporaries(const fs::path& folder) {
    for (const auto& e : fs::directory_iterator(folder))
      EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  }
  test::TempDir dir;
  const std::string good = "previous good output\n";
};

TEST_F(FaultOutput, RenderOverTheFileSizeLimitIsAnOutputErrorAndKeepsThePreviousPng) {
  // Needs no root: under a 1 KiB file-size limit (SIGXFSZ ignored) write() fails with EFBIG.
  save_pattern(dir / "big.json", test::random_pattern(256, 256, 300, 6, 30, 3));
  const fs::path png = dir / "out.png";
  test::write_text(png, good);
  const std::string script = "ulimit -f 2 && trap '' XFSZ && exec \"$0\" \"$@\"";
  const auto r = test::run_program("/bin/sh", {"-c", script, LIGHTPLAN_BINARY, "render", (dir / "big.json").string(),
                                               "-o", png.string(), "--force"});
  expect_output_error(r, png.string() + ": ", "File too large");
  EXPECT_EQ(test::read_text(png), good);
  expect_no_temporaries(dir.path());
}

TEST_F(FaultOutput, ARunFileOverTheFileSizeLimitIsAnOutputErrorNotACrash) {
  // HDF5 cannot even flush the new file's header under a 2 KiB limit. This once ended in a
  // segfault in HDF5's exit handler (exit 139), after an "internal error".
  Image guide(64, 48, 1, 0.5f);
  write_image(dir / "guide.png", guide);
  test::write_text(dir / "o.json", R"({"stop": {"max_iterations": 5, "max_seconds": 0}, "track": {"preview": false}})");
  const std::string script = "ulimit -f 2 && trap '' XFSZ && exec \"$0\" \"$@\"";
  for (const char* layers : {"", "layered"}) {
    SCOPED_TRACE(layers);
    if (*layers)
      test::write_text(dir / "o.json", R"({"stop": {"max_iterations": 5, "max_seconds": 0}, "layers": [{}, {}]})");
    const auto r = test::run_program(
        "/bin/sh", {"-c", script, LIGHTPLAN_BINARY, "optimize", (dir / "o.json").string(), "--guide",
                    (dir / "guide.png").string(), "--quiet", "-o", (dir / "run.h5").string(), "--force"});
    expect_output_error(r, (dir / "run.h5").string() + ": ", "HDF5: cannot");
    EXPECT_NE(r.err.find("(File too large)"), std::string::npos) << r.err;  // HDF5's reason, on the one line
    EXPECT_FALSE(fs::exists(dir / "run.h5"));                               // a run that never began leaves no file
  }
}

TEST_F(FaultOutput, FailingFfmpegKeepsThePreviousVideo) {
  // One fake ffmpeg fails, the other "succeeds" without writing its output file.
  test::write_text(dir / "ffmpeg_fails", "#!/bin/sh\ncat > /dev/null\nexit 1\n");
  test::write_text(dir / "ffmpeg_writes_nothing", "#!/bin/sh\ncat > /dev/null\nexit 0\n");
  for (auto [fake, reason] :
       {std::pair{"ffmpeg_fails", "ffmpeg failed (exit status 1"}, {"ffmpeg_writes_nothing", "ffmpeg wrote no file"}}) {
    SCOPED_TRACE(fake);
    fs::permissions(dir / fake, fs::perms::owner_all);
    test::write_text(dir / "v.mp4", good);
    const auto r = animate({"--frames", "20", "-o", (dir / "out").string(), "--video", (dir / "v.mp4").string(),
                            "--no-sequence", "--ffmpeg", (dir / fake).string()});
    expect_output_error(r, (dir / "v.mp4").string() + ":", reason);
    EXPECT_EQ(test::read_text(dir / "v.mp4"), good);
    expect_no_temporaries(dir.path());
  }
}

TEST_F(FaultOutput, VideoOnAFullDiskKeepsThePreviousVideo) {
  if (find_program("ffmpeg").empty()) GTEST_SKIP() << "no ffmpeg on PATH";
  // /dev/full does not apply: the video goes to a temporary beside the target, i.e. into /dev.
  TmpfsMount disk(dir / "disk", "200k");
  if (!disk.ok()) GTEST_SKIP() << "cannot mount a tmpfs here (" << disk.why() << "); full-disk case not tested";
  test::write_text(dir / "disk" / "v.mp4", good);
  disk.fill();
  const auto r = animate(
      {"--frames", "48", "-o", (dir / "out").string(), "--video", (dir / "disk" / "v.mp4").string(), "--no-sequence"});
  expect_output_error(r, (dir / "disk" / "v.mp4").string() + ":", "ffmpeg");  // its own line above says why
  EXPECT_EQ(test::read_text(dir / "disk" / "v.mp4"), good);
  expect_no_temporaries(dir / "disk");
}

TEST_F(FaultOutput, FramesOnAFullDiskKeepThePreviousFrame) {
  TmpfsMount disk(dir / "disk", "200k");
  if (!disk.ok()) GTEST_SKIP() << "cannot mount a tmpfs here (" << disk.why() << "); full-disk case not tested";
  fs::create_directories(dir / "disk" / "out");
  test::write_text(dir / "disk" / "out" / "frame.0000.png", good);
  disk.fill();
  const auto r = animate({"--frames", "5", "-o", (dir / "disk" / "out").string()});
  expect_output_error(r, (dir / "disk" / "out" / "frame.").string(), "No space left on device");
  EXPECT_EQ(test::read_text(dir / "disk" / "out" / "frame.0000.png"), good);
  expect_no_temporaries(dir / "disk" / "out");
}

TEST_F(FaultOutput, FrameFolderTurningReadOnlyMidRunKeepsThePreviousFrames) {
  TmpfsMount disk(dir / "disk", "64m");
  if (!disk.ok()) GTEST_SKIP() << "cannot mount a tmpfs here (" << disk.why() << "); read-only case not tested";
  // Root ignores permission bits, so "read-only" has to come from the mount. Every frame name
  // already holds a previous good file, so whichever frame the failure hits must still hold it.
  const int frames = 3000;
  const fs::path out = dir / "disk" / "out";
  fs::create_directories(out);
  auto name = [&](int i) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "frame.%04d.png", i);
    return out / buf;
  };
  for (int i = 0; i < frames; ++i) test::write_text(name(i), good);
  std::atomic<bool> remounted{false}, done{false};
  std::thread flipper([&] {
    // Wait for a few new frames, then remount; a remount fails (EBUSY) while a file is open for
    // writing, so retry until it lands between two frames.
    while (!done && test::read_text(name(3)) == good) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    while (!done && !(remounted = disk.remount_read_only()))
      std::this_thread::sleep_for(std::chrono::microseconds(200));
  });
  const auto r = animate({"--frames", std::to_string(frames), "-o", out.string()});
  done = true;
  flipper.join();
  if (!remounted) GTEST_SKIP() << "the run finished before the folder could be remounted read-only";
  expect_output_error(r, (out / "frame.").string(), "Read-only file system");
  int fresh = 0, kept = 0;
  for (int i = 0; i < frames; ++i) {
    const std::string bytes = test::read_text(name(i));
    if (bytes == good) {
      ++kept;
    } else {
      EXPECT_EQ(bytes.rfind("\x89PNG", 0), 0u) << name(i) << " is neither the old file nor a whole PNG";
      ++fresh;
    }
  }
  EXPECT_GE(fresh, 3);  // frames 1..3 (numbering starts at 1) were written before the remount
  EXPECT_GE(kept, 1);
  EXPECT_EQ(test::count_files(out), frames);
  expect_no_temporaries(out);
}

}  // namespace
}  // namespace lp
