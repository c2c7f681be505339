// `lightplan optimize` as a user runs it: bad inputs (exit 2, one line, nothing left behind),
// the artist's stop (SIGINT), and a killed run (SIGKILL) whose run file still opens.
// These need a real guide loader (framework/image/guide.cpp).
#include <gtest/gtest.h>

#include <hdf5.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <OpenImageIO/imageio.h>
#include <chrono>
#include <cmath>
#include <thread>

#include "framework/track/hdf5_read.h"
#include "framework/track/hdf5_util.h"
#include "tests/support/test_support.h"

namespace lp {
namespace {

namespace fs = std::filesystem;
using h5::Handle;

void write_guide_png(const fs::path& path, int w, int h) {
  std::vector<unsigned char> px(static_cast<std::size_t>(w) * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double dx = x - 0.45 * w, dy = y - 0.5 * h;
      px[static_cast<std::size_t>(y) * w + x] =
          static_cast<unsigned char>(255.0 * std::exp(-(dx * dx + dy * dy) / (2 * 0.2 * w * 0.2 * w)));
    }
  auto out = OIIO::ImageOutput::create(path.string());
  ASSERT_TRUE(out);
  ASSERT_TRUE(out->open(path.string(), OIIO::ImageSpec(w, h, 1, OIIO::TypeDesc::UINT8)));
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, px.data()));
  out->close();
}

struct Fixture : ::testing::Test {
  test::TempDir dir;
  fs::path guide = dir / "guide.png";
  fs::path config = dir / "config.json";
  void SetUp() override {
    write_guide_png(guide, 128, 128);
    test::write_text(config, "{}");
  }
  std::vector<std::string> base(const std::vector<std::string>& extra) {
    std::vector<std::string> a = {"optimize", config.string(),  "--guide",        guide.string(),
                                  "--shapes", "builtin:circle", "builtin:square", "--quiet"};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }
  // Runs a bad invocation: exit 2, one "lightplan: error:" line containing `expect`, no new file.
  void expect_refused(const std::vector<std::string>& args, const std::string& expect) {
    const int before = test::count_files(dir.path());
    const test::CliResult r = test::run_cli(args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.err.rfind("lightplan: error: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(expect), std::string::npos) << r.err;
    EXPECT_EQ(test::count_files(dir.path()), before) << r.err;
  }
};

using OptimizeCli = Fixture;

TEST_F(OptimizeCli, EmptyConfigRunsOnDefaultsAndWritesEveryOutput) {
  const auto r = test::run_cli(base({"--max-iterations", "30", "-o", (dir / "run.h5").string()}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* f : {"run.h5", "run.pattern.json", "run.png", "run.preview.png"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  Handle file(H5Fopen((dir / "run.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  ASSERT_GE(file.get(), 0);
  EXPECT_EQ(h5::get_string_attribute(file, "status"), "done");
  EXPECT_NE(h5::get_string_attribute(file, "guide_sha1"), "");
  // The reference's search, timed before the run clock started (NaN: not written).
  const double found = h5::number_attribute<double>(file, "quality_reference_seconds", H5T_NATIVE_DOUBLE, NAN);
  EXPECT_TRUE(found >= 0.0 && found < 60.0) << found;
  EXPECT_NE(test::read_text(dir / "run.pattern.json").find("\"width\": 128"), std::string::npos);
}

TEST_F(OptimizeCli, MalformedJsonGivesLineAndColumn) {
  test::write_text(config, "{\n  \"seed\": 1,\n  oops\n}\n");
  expect_refused(base({"-o", (dir / "run.h5").string()}), "line 3, column");
}

TEST_F(OptimizeCli, WrongTypeUnknownKeysAndBadValuesAreRefused) {
  const auto out = (dir / "run.h5").string();
  test::write_text(config, R"({"seed": "one"})");
  expect_refused(base({"-o", out}), "/seed");
  test::write_text(config, R"({"sede": 1})");
  expect_refused(base({"-o", out}), "/sede: unknown key");
  test::write_text(config, R"({"strategy": {"lambda_creat": 0.3}})");
  expect_refused(base({"-o", out}), "/strategy/lambda_creat: unknown key");
  test::write_text(config, R"({"strategy": {"type": "cell_heuristic", "lambda_del": 0.3}})");
  expect_refused(base({"-o", out}), "/strategy/lambda_del = 0.3: must satisfy -1 < lambda_del <= lambda_rec <= 0");
  test::write_text(config, R"({"strategy": {"candidates": 0}})");
  expect_refused(base({"-o", out}), "/strategy/candidates = 0");
  test::write_text(config, R"({"objective": {"type": "psnr"}})");
  expect_refused(base({"-o", out}),
                 "/objective/type = \"psnr\": unknown objective (expected one of: mean_abs, density, in_motion)");
  test::write_text(config, R"({"objective": {"type": "density", "sigma": 0}})");
  expect_refused(base({"-o", out}),
                 "/objective/sigma = 0: must be in [0.25, 64] (pixels; at most a third of the render's longer side)");
  test::write_text(config, R"({"objective": {"type": "mean_abs", "sigma": 2}})");
  expect_refused(base({"-o", out}), "/objective/sigma: unknown key");
  test::write_text(config, R"({"strategy": {"moves": {"scale": -1}}})");
  expect_refused(base({"-o", out}), "/strategy/moves/scale = -1: must be a weight in [0, 1e6]");
  test::write_text(config, R"({"strategy": {"moves": {"jump": 1}}})");
  expect_refused(base({"-o", out}), "/strategy/moves/jump: unknown key");
  test::write_text(config, R"({"stop": {"max_seconds": -1}})");
  expect_refused(base({"-o", out}), "/stop/max_seconds = -1");
  test::write_text(config, "{}");
  expect_refused(base({"--set", "strategy.lambda_cre=nan", "-o", out}),
                 "/strategy/lambda_cre = \"nan\": must be a number");
  expect_refused(base({"--set", "track.candidates_every=0", "-o", out}),
                 "/track/candidates_every = 0: must be an integer in [1, ");
  expect_refused(base({"--set", "track.candidates_every=1.5", "-o", out}),
                 "/track/candidates_every = 1.5: must be an integer");
  expect_refused(base({"--set", "track.candidates_mb_per_min=-1", "-o", out}),
                 "/track/candidates_mb_per_min = -1: must be >= 0");
  expect_refused(base({"--max-seconds", "-2", "-o", out}), "--max-seconds");
  expect_refused(base({"--strategy", "genetic", "-o", out}), "/strategy/type = \"genetic\"");
}

TEST_F(OptimizeCli, ABadConvergenceRuleIsRefusedNamingItsField) {
  const auto out = (dir / "run.h5").string();
  const std::string file = config.string() + ": /stop/";
  test::write_text(config, R"({"stop": {"converge_window_s": 0}})");
  expect_refused(base({"-o", out}), file + "converge_window_s = 0: must be > 0");
  test::write_text(config, R"({"stop": {"converge_window_s": -2}})");
  expect_refused(base({"-o", out}), file + "converge_window_s = -2: must be > 0");
  test::write_text(config, R"({"stop": {"converge_threshold": 1}})");
  expect_refused(base({"-o", out}), file + "converge_threshold = 1: must be in [0, 1)");
  test::write_text(config, R"({"stop": {"converge_threshold": -0.01}})");
  expect_refused(base({"-o", out}), file + "converge_threshold = -0.01: must be in [0, 1)");
  test::write_text(config, R"({"stop": {"converge_fraction": 1}})");
  expect_refused(base({"-o", out}), file + "converge_fraction = 1: must be in [0, 1)");
  test::write_text(config, R"({"stop": {"converge": "yes"}})");
  expect_refused(base({"-o", out}), file + "converge");
  test::write_text(config, "{}");
  expect_refused(base({"--set", "stop.converge_window_s=0", "-o", out}), "stop.converge_window_s");
}

TEST_F(OptimizeCli, BadOutputPathsAreRefused) {
  expect_refused(base({"-o", (guide / "run.h5").string()}), "guide.png is not a folder");  // a file used as a folder
  expect_refused(base({"-o", (guide / "sub" / "run.h5").string()}), "guide.png is not a folder");
  if (::access("/proc/sys", W_OK) != 0) {
    // An output that cannot be written is an output error (issue #18): exit 1, one line.
    const test::CliResult r = test::run_cli(base({"-o", "/proc/sys/run.h5"}));
    EXPECT_EQ(r.exit_code, 1) << r.err;
    EXPECT_EQ(r.err.rfind("lightplan: error: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find("not writable"), std::string::npos) << r.err;
  } else {
    GTEST_SKIP() << "no read-only folder to test with (running as root)";
  }
}

TEST_F(OptimizeCli, AnExistingOutputIsKeptUnlessForced) {
  test::write_text(dir / "run.h5", "precious");
  expect_refused(base({"--max-iterations", "5", "-o", (dir / "run.h5").string()}), "already exists (use --force");
  EXPECT_EQ(test::read_text(dir / "run.h5"), "precious");
  const auto r = test::run_cli(base({"--max-iterations", "5", "--force", "-o", (dir / "run.h5").string()}));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(test::read_text(dir / "run.h5"), "precious");
}

TEST_F(OptimizeCli, SigintFinishesTheIterationAndClosesTheRunFile) {
  const fs::path out = dir / "run.h5";
  // Without the convergence rule: this small guide settles within seconds, a loaded machine may
  // be slower to send the signal.
  const pid_t pid = test::spawn_cli(base({"--max-seconds", "60", "--set", "stop.converge=false", "-o", out.string()}),
                                    dir / "log.txt");
  test::wait_for_file(out, 20);
  std::this_thread::sleep_for(std::chrono::milliseconds(800));
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << test::read_text(dir / "log.txt");
  EXPECT_EQ(WEXITSTATUS(status), 0) << test::read_text(dir / "log.txt");
  EXPECT_TRUE(fs::exists(dir / "run.pattern.json"));
  EXPECT_TRUE(fs::exists(dir / "run.png"));
  Handle file(H5Fopen(out.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  ASSERT_GE(file.get(), 0);
  EXPECT_EQ(h5::get_string_attribute(file, "status"), "stopped");
  EXPECT_EQ(h5::get_string_attribute(file, "stop_reason"), "interrupted");
  Handle fin(H5Dopen2(file, "/pattern/final", H5P_DEFAULT), H5Dclose);
  Handle space(H5Dget_space(fin), H5Sclose);
  EXPECT_GT(H5Sget_simple_extent_npoints(space), 0);
}

TEST_F(OptimizeCli, SigkillLeavesAReadableFileWithEveryFlushedIteration) {
  const fs::path out = dir / "run.h5";
  const pid_t pid = test::spawn_cli(base({"--max-seconds", "60", "--set", "stop.converge=false", "-o", out.string()}),
                                    dir / "log.txt");
  test::wait_for_file(out, 20);
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  Handle file(H5Fopen(out.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, H5P_DEFAULT), H5Fclose);
  ASSERT_GE(file.get(), 0) << "the killed run's file does not open";
  EXPECT_EQ(h5::get_string_attribute(file, "status"), "running");
  // Every column as the readers take it: cut to the rows /iterations/committed names.
  const auto rows = static_cast<std::size_t>(h5::committed_iterations(file, ""));
  for (const char* name : {"z_min", "z_max", "z_reference", "accepted", "instances", "evaluations", "wall_s"})
    EXPECT_EQ(h5::read_iteration_column(file, "", name).size(), rows) << name;
  ASSERT_GT(rows, 0u);
  // Flushed at least once a second: the rows cover the run up to at most ~1 s before the kill.
  const auto wall = h5::read_iteration_column(file, "", "wall_s");
  EXPECT_GT(wall.back(), 0.5);
  for (std::size_t i = 1; i < wall.size(); ++i) EXPECT_GE(wall[i], wall[i - 1]);
}

}  // namespace
}  // namespace lp
