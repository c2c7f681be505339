// Issue #29, item 7: replay of a run whose pattern says an absurd size. At 16384x16384 replay took
// 4.0 GB (and ffmpeg as much again) against a 1.5 GiB budget before ffmpeg refused the size; at
// 8192x8192 over 60 s. The budget is checked before the first frame is allocated. A signal ends
// replay with its temporary removed and its ffmpeg gone, as render's and export's do (SIGTERM left
// "w.mp4.tmp-PID", which ffmpeg went on to fill after lightplan died).
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "framework/track/hdf5_util.h"
#include "tests/support/hostile.h"

namespace lp {
namespace {

namespace fs = std::filesystem;

fs::path make_run(const test::TempDir& dir) {
  const fs::path run = dir / "run.h5";
  // Started empty: the guide start's thousands of instances leave a run this short no room
  // under the size cap for a snapshot, and replay needs one.
  const test::CliResult r =
      test::run_cli({"optimize", "--guide", (test::source_dir() / "experiments/assets/strokes.png").string(),
                     "--shapes", "builtin:circle", "--threads", "1", "--quiet", "--max-iterations", "40", "--set",
                     "strategy.start=empty", "-o", run.string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return run;
}

// The same run, its pattern saying it is `side` x `side` (the instances' positions are unchanged).
fs::path resized(const test::TempDir& dir, const fs::path& run, int side) {
  const fs::path out = dir / ("big" + std::to_string(side) + ".h5");
  fs::copy_file(run, out, fs::copy_options::overwrite_existing);
  const hid_t file = H5Fopen(out.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  EXPECT_GE(file, 0);
  const hid_t group = H5Gopen2(file, "pattern", H5P_DEFAULT);
  EXPECT_GE(group, 0);
  h5::set_int_attribute(group, "width", side);
  h5::set_int_attribute(group, "height", side);
  H5Gclose(group);
  H5Fclose(file);
  return out;
}

TEST(ReplayLimits, AnAbsurdSizeIsRefusedByTheBudgetBeforeAnyFrame) {
  test::TempDir dir;
  const fs::path run = make_run(dir);
  for (const int side : {8192, 16384}) {
    for (const std::string out : {"w.mp4", "w.gif"}) {
      SCOPED_TRACE(std::to_string(side) + " " + out);
      const fs::path big = resized(dir, run, side);
      const test::CliResult r = test::run_cli({"replay", big.string(), "-o", (dir / out).string()});
      test::expect_error(r, 2, big.string() + " /pattern: ", "more than the memory budget");
      EXPECT_LT(r.max_rss_kb, 400 * 1024) << "the frames were allocated";
      EXPECT_FALSE(fs::exists(dir / out));
    }
  }
}

TEST(ReplayLimits, ASizeWithinTheBudgetIsReplayed) {
  test::TempDir dir;
  const fs::path big = resized(dir, make_run(dir), 1024);
  const test::CliResult r = test::run_cli({"replay", big.string(), "-o", (dir / "w.gif").string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "w.gif"));
}

bool gone(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string pid_field, name, state;
  return !(stat >> pid_field >> name >> state) || state == "Z";
}

// An "ffmpeg" that makes its output file, says its pid, and never reads: replay blocks on its
// first frame with the temporary in place, which makes the moment of the signal deterministic.
fs::path stuck_ffmpeg(const test::TempDir& dir) {
  const fs::path program = dir / "stuck-ffmpeg";
  test::write_text(program, "#!/bin/bash\nout=\"${@: -1}\"\n: > \"${out#file:}\"\necho $$ > \"" +
                                (dir / "ffmpeg.pid").string() + "\"\nexec sleep 300\n");
  fs::permissions(program, fs::perms::owner_all);
  return program;
}

void expect_signal_cleans_up(int sig) {
  test::TempDir dir;
  const fs::path run = make_run(dir), out = dir / "w.mp4";
  const pid_t pid = test::spawn_cli(
      {"replay", run.string(), "-o", out.string(), "--ffmpeg", stuck_ffmpeg(dir).string()}, dir / "log.txt");
  ASSERT_GT(pid, 0);
  ASSERT_TRUE(test::wait_for_file(dir / "ffmpeg.pid", 60)) << test::read_text(dir / "log.txt");
  const pid_t ffmpeg = std::stoi(test::read_text(dir / "ffmpeg.pid"));
  ::kill(pid, sig);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << test::read_text(dir / "log.txt");
  EXPECT_EQ(WTERMSIG(status), sig);
  const bool ffmpeg_gone = gone(ffmpeg);
  if (!ffmpeg_gone) ::kill(ffmpeg, SIGKILL);
  EXPECT_TRUE(ffmpeg_gone) << "ffmpeg outlived replay";
  for (const auto& e : fs::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << "left behind: " << e.path();
  EXPECT_FALSE(fs::exists(out));
}

TEST(ReplayLimits, CtrlCEndsReplayWithItsTemporaryAndFfmpegGone) { expect_signal_cleans_up(SIGINT); }

TEST(ReplayLimits, SigtermEndsReplayWithItsTemporaryAndFfmpegGone) { expect_signal_cleans_up(SIGTERM); }

}  // namespace
}  // namespace lp
