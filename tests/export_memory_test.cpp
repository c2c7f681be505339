// Export streams its keys (issue 18): 20,000 instances x 1,000 frames, 800 MB of keys, export in
// under 1 GB of peak resident memory (it took 2.7 GB when the whole track, the glTF buffer and its
// serialized copy were held at once). The peak is the child's own, from wait4's rusage. The poses
// come from the test_sine motion: the keys are what is measured, and the animation motion's fuzzy
// C-means alone takes ~50 s of CPU on 20,000 instances (its state is a few MB; with it the same
// export peaked at 486 MB).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fcntl.h>

#include "framework/pattern/pattern_io.h"
#include "tests/support/random_pattern.h"
#include "tests/support/test_support.h"
#include "tests/support/sanitizers.h"

namespace lp {
namespace {

namespace fs = std::filesystem;

TEST(ExportMemory, TwentyThousandInstancesTimesAThousandFramesStayUnderOneGigabyte) {
  LIGHTPLAN_SCALE_TEST_NOT_UNDER_SANITIZERS("peak RSS of 20,000 instances x 1,000 frames");
  test::TempDir dir;
  save_pattern(dir / "p.json", test::random_pattern(1920, 1080, 20000, 4, 12, 90, true));
  test::write_text(dir / "c.json", R"({"export": {"motion": "test_sine"}})");
  const std::string out = (dir / "scene.glb").string();
  std::vector<std::string> args = {
      LIGHTPLAN_BINARY, "export", (dir / "p.json").string(), (dir / "c.json").string(), "--frames", "1000", "-o", out};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string log = (dir / "log.txt").string();
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 1);
    ::dup2(fd, 2);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  ASSERT_GT(pid, 0);
  int status = 0;
  rusage usage{};
  ASSERT_EQ(::wait4(pid, &status, 0, &usage), pid);
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << test::read_text(log);
  const double peak_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in kB on Linux
  std::printf("export of 20000 x 1000: peak RSS %.0f MB, %s\n", peak_mb, test::read_text(log).c_str());
  EXPECT_LT(peak_mb, 1024.0);
  // It did write the whole track: 40 bytes per instance-frame.
  EXPECT_GT(fs::file_size(out), 20000ull * 1000ull * 40ull);
  for (const auto& e : fs::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << e.path();
}

}  // namespace
}  // namespace lp
