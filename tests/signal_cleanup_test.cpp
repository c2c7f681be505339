// A command ended by a signal leaves no temporary beside its outputs: export is stopped by SIGTERM
// and by SIGINT while it writes a large scene (20,000 instances x 1,000 frames, several seconds),
// once its temporaries exist; the process must die of that signal with no "*.tmp-<pid>" left and
// no scene in place. (Before temporaries.h, both files stayed: "scene.glb.buffer.tmp-PID".)
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>

#include <chrono>
#include <filesystem>
#include <string>
#include <thread>

#include "framework/core/temporaries.h"
#include "framework/pattern/pattern_io.h"
#include "tests/support/random_pattern.h"
#include "tests/support/test_support.h"

namespace lp {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> temporaries_in(const fs::path& dir) {
  std::vector<fs::path> found;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().filename().string().find(".tmp-") != std::string::npos) found.push_back(e.path());
  return found;
}

void expect_signal_leaves_no_temporary(int sig) {
  test::TempDir dir;
  save_pattern(dir / "p.json", test::random_pattern(1920, 1080, 20000, 3, 10, 7));
  test::write_text(dir / "c.json", R"({"export": {"motion": "test_sine"}})");
  const fs::path out = dir / "scene.glb";
  const pid_t pid = test::spawn_cli(
      {"export", (dir / "p.json").string(), (dir / "c.json").string(), "--frames", "1000", "-o", out.string()},
      dir / "log.txt");
  ASSERT_GT(pid, 0);
  const auto t0 = std::chrono::steady_clock::now();
  bool seen = false;
  while (!seen && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60)) {
    seen = !temporaries_in(dir.path()).empty();
    if (!seen) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(20));  // well into writing them
  ::kill(pid, sig);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(seen) << "no temporary appeared: " << test::read_text(dir / "log.txt");
  ASSERT_TRUE(WIFSIGNALED(status)) << "the export ended before the signal: " << test::read_text(dir / "log.txt");
  EXPECT_EQ(WTERMSIG(status), sig);
  for (const fs::path& t : temporaries_in(dir.path())) ADD_FAILURE() << "left behind: " << t;
  EXPECT_FALSE(fs::exists(out));
}

TEST(SignalCleanup, SigtermDuringAnExportLeavesNoTemporary) { expect_signal_leaves_no_temporary(SIGTERM); }

TEST(SignalCleanup, CtrlCDuringAnExportLeavesNoTemporary) { expect_signal_leaves_no_temporary(SIGINT); }

// nohup starts a command with SIGHUP ignored, a shell's background job with SIGINT ignored: the
// cleanup must not make those signals end it.
TEST(SignalCleanup, ASignalTheProcessIgnoresStaysIgnored) {
  struct sigaction saved[3]{}, ignore{}, now{};
  ignore.sa_handler = SIG_IGN;
  sigemptyset(&ignore.sa_mask);
  sigaction(SIGHUP, &ignore, &saved[0]);
  sigaction(SIGTERM, nullptr, &saved[1]);
  sigaction(SIGINT, nullptr, &saved[2]);
  clean_temporaries_on_signals();
  sigaction(SIGHUP, nullptr, &now);
  EXPECT_EQ(now.sa_handler, SIG_IGN);
  sigaction(SIGTERM, nullptr, &now);
  EXPECT_NE(now.sa_handler, SIG_IGN);
  EXPECT_NE(now.sa_handler, SIG_DFL);
  sigaction(SIGHUP, &saved[0], nullptr);
  sigaction(SIGTERM, &saved[1], nullptr);
  sigaction(SIGINT, &saved[2], nullptr);
}

}  // namespace
}  // namespace lp
