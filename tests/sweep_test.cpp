// `lightplan sweep` as a user runs it: grid expansion and ids, invalid λ points skipped and listed,
// parallel runs with an index, resuming after the sweep was SIGKILLed, shards, and bad input
// (exit 2, one line). Runs are 0.3 s on a 32x32 guide so the whole suite takes seconds.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <hdf5.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <OpenImageIO/imageio.h>
#include <chrono>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "framework/track/hdf5_util.h"
#include "tests/support/test_support.h"

extern char** environ;

namespace lp {
namespace {

namespace fs = std::filesystem;
using h5::Handle;

void write_guide(const fs::path& path) {
  const int w = 32, h = 32;
  std::vector<unsigned char> px(w * h);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) px[y * w + x] = (x - 16) * (x - 16) + (y - 16) * (y - 16) < 100 ? 255 : 0;
  auto out = OIIO::ImageOutput::create(path.string());
  ASSERT_TRUE(out);
  ASSERT_TRUE(out->open(path.string(), OIIO::ImageSpec(w, h, 1, OIIO::TypeDesc::UINT8)));
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, px.data()));
  out->close();
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

std::string attr(const fs::path& file, const char* name) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  Handle f(H5Fopen(file.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, H5P_DEFAULT), H5Fclose);
  if (f.get() < 0) return "<unopenable>";
  return h5::get_string_attribute(f, name);
}

std::vector<std::string> index_strings(const fs::path& index, const char* name) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  Handle f(H5Fopen(index.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  Handle d(H5Dopen2(f, name, H5P_DEFAULT), H5Dclose);
  Handle space(H5Dget_space(d), H5Sclose);
  std::vector<char*> p(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
  Handle type = h5::vl_string_type();
  if (!p.empty()) H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data());
  std::vector<std::string> out(p.begin(), p.end());
  if (!p.empty()) H5Dvlen_reclaim(type, space, H5P_DEFAULT, p.data());
  return out;
}

struct Sweep : ::testing::Test {
  test::TempDir dir;
  fs::path exp = dir / "exp.json";
  fs::path out = dir / "out";
  void SetUp() override { write_guide(dir / "guide.png"); }
  // `extra` may give its own "budget" (a key appears once in a JSON object).
  void write_experiment(const std::string& grid, const std::string& extra = "\"seeds\": [1, 2]") {
    const std::string budget =
        extra.find("\"budget\"") == std::string::npos ? R"("budget": {"max_seconds": 0.3}, )" : "";
    test::write_text(exp, R"({"guide": "guide.png", "base": {"size": [32, 32], "shapes": ["builtin:circle"],
      "strategy": {"type": "cell_heuristic", "candidates": 2, "cell_size": 8, "scale_min": 2, "scale_max": 6, "initial_count": 4},
      "track": {"pattern_every": 0}}, )" +
                              budget + R"("threads": 1, "target_z": 0.2,
      "grid": )" + grid + ", " +
                              extra + "}");
  }
  test::CliResult sweep(std::vector<std::string> extra) {
    std::vector<std::string> a = {"sweep", exp.string(), "-o", out.string()};
    a.insert(a.end(), extra.begin(), extra.end());
    return test::run_cli(a);
  }
  void expect_refused(const test::CliResult& r, const std::string& expect) {
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.err.rfind("lightplan: error: ", 0), 0u) << r.err;
    EXPECT_EQ(lines(r.err).size(), 1u) << r.err;
    EXPECT_NE(r.err.find(expect), std::string::npos) << r.err;
  }
};

TEST_F(Sweep, ListExpandsTheGridDeterministically) {
  write_experiment(R"({"strategy.lambda_cre": [0.2, 0.3], "strategy.candidates": [2, 3]})");
  const auto a = sweep({"--list"}), b = sweep({"--list"});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_EQ(a.out, b.out);
  const auto l = lines(a.out);
  ASSERT_EQ(l.size(), 8u);  // 2 x 2 points x 2 seeds
  std::set<std::string> ids;
  for (std::size_t i = 0; i < l.size(); ++i) {
    char prefix[32];
    std::snprintf(prefix, sizeof prefix, "run-%04zu-", i);
    EXPECT_EQ(l[i].rfind(prefix, 0), 0u) << l[i];
    const std::string id = l[i].substr(0, l[i].find('\t'));
    EXPECT_EQ(id.size(), 17u);
    ids.insert(id);
    EXPECT_NE(l[i].find("--run " + id), std::string::npos) << l[i];
  }
  EXPECT_EQ(ids.size(), 8u);
}

TEST_F(Sweep, InvalidLambdaPointsAreSkippedAndListed) {
  write_experiment(R"({"strategy.lambda_inc": [0.05, 0.5], "strategy.lambda_cre": [0.3]})");
  const auto r = sweep({"--list"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(lines(r.out).size(), 2u);  // one valid point x 2 seeds
  EXPECT_NE(r.err.find("skipped 1 invalid point"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("lambda_inc"), std::string::npos) << r.err;  // the strategy's own message
}

TEST_F(Sweep, InvalidPointsAreAnErrorWithoutSkipInvalid) {
  write_experiment(R"({"strategy.lambda_inc": [0.05, 0.5]})", R"("skip_invalid": false)");
  expect_refused(sweep({"--list"}), "skip_invalid");
  write_experiment(R"({"strategy.lambda_inc": [0.5, 0.6]})");
  expect_refused(sweep({"--list"}), "every point is invalid");
  write_experiment(R"({"strategy.lambda_crx": [0.1]})");
  expect_refused(sweep({"--list"}), "lambda_crx");
}

TEST_F(Sweep, AGridOverGuidesRunsEachOnItsGuideRelativeToTheExperiment) {
  // The cell heuristic's defaults are settled over every bundled guide this way
  // (experiments/lambda_ablation.json); the sweep runs from another folder than the experiment's.
  fs::create_directories(dir / "assets");
  write_guide(dir / "assets" / "second.png");
  write_experiment(R"({"guide": ["guide.png", "assets/second.png"]})",
                   R"("seeds": [1], "budget": {"max_iterations": 3})");
  const auto r = sweep({"--jobs", "2", "--quiet"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto files = index_strings(out / "index.h5", "/summary/file");
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(attr(out / files[0], "guide_path"), (dir / "guide.png").lexically_normal().string());
  EXPECT_EQ(attr(out / files[1], "guide_path"), (dir / "assets" / "second.png").lexically_normal().string());
}

TEST_F(Sweep, RunsInParallelWritesTheIndexAndSkipsFinishedRuns) {
  write_experiment(R"({"strategy.lambda_cre": [0.2, 0.3]})");
  const auto r = sweep({"--jobs", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const fs::path index = out / "index.h5";
  ASSERT_TRUE(fs::exists(index));
  EXPECT_EQ(attr(index, "schema"), "lightplan-sweep");
  const auto ids = index_strings(index, "/summary/id"), status = index_strings(index, "/summary/status");
  ASSERT_EQ(ids.size(), 4u);
  std::map<std::string, std::string> run_ids;
  for (std::size_t i = 0; i < ids.size(); ++i) {
    EXPECT_EQ(status[i], "done") << ids[i];
    run_ids[ids[i]] = attr(out / "runs" / (ids[i] + ".h5"), "run_id");
  }
  {  // the external links resolve to each run's root
    Handle f(H5Fopen(index.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
    for (const auto& id : ids) {
      Handle g(H5Gopen2(f, ("/runs/" + id + "/iterations").c_str(), H5P_DEFAULT), H5Gclose);
      EXPECT_GE(g.get(), 0) << id;
    }
  }
  const auto again = sweep({"--jobs", "2"});
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_NE(again.out.find("4 already done, 0 to run"), std::string::npos) << again.out;
  for (const auto& [id, run_id] : run_ids) EXPECT_EQ(attr(out / "runs" / (id + ".h5"), "run_id"), run_id);
  EXPECT_EQ(sweep({"--check"}).exit_code, 0);
}

TEST_F(Sweep, ResumesAfterTheSweepIsKilledWithoutRunningAnythingTwice) {
  write_experiment(R"({"strategy.lambda_cre": [0.2, 0.3, 0.4]})");  // 6 runs, one at a time
  const auto list = lines(sweep({"--list"}).out);
  ASSERT_EQ(list.size(), 6u);
  const fs::path log = dir / "first.log";
  std::string binary = LIGHTPLAN_BINARY;
  std::vector<std::string> argv = {binary, "sweep", exp.string(), "-o", out.string(), "--jobs", "1"};
  std::vector<char*> cargv;
  for (auto& a : argv) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  pid_t pid = -1;
  ASSERT_EQ(posix_spawn(&pid, binary.c_str(), &fa, nullptr, cargv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  // Kill it once two runs are done, while the third is going.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (test::read_text(log).find("[2/6]") == std::string::npos && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  std::map<std::string, std::string> before;
  for (const auto& l : list) {
    const std::string id = l.substr(0, l.find('\t'));
    const fs::path f = out / "runs" / (id + ".h5");
    if (fs::exists(f) && attr(f, "status") == "done") before[id] = attr(f, "run_id");
  }
  ASSERT_GE(before.size(), 2u) << test::read_text(log);
  const auto r = sweep({"--jobs", "2"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  const auto ids = index_strings(out / "index.h5", "/summary/id"),
             st = index_strings(out / "index.h5", "/summary/status");
  ASSERT_EQ(ids.size(), 6u);
  for (const auto& s : st) EXPECT_EQ(s, "done");
  for (const auto& [id, run_id] : before) EXPECT_EQ(attr(out / "runs" / (id + ".h5"), "run_id"), run_id) << id;
  // Exactly the runs that were not done were run now (the orphan's run was waited for, not redone).
  int ran_now = 0;
  for (const auto& l : lines(r.out)) ran_now += l.find(" done in ") != std::string::npos ? 1 : 0;
  EXPECT_LE(ran_now, static_cast<int>(6 - before.size()));
  EXPECT_GE(ran_now, static_cast<int>(6 - before.size()) - 1);
}

TEST_F(Sweep, SigtermStopsTheRunsAndLeavesThemToRedo) {
  write_experiment(R"({"strategy.lambda_cre": [0.3]})", R"("seeds": [1, 2], "budget": {"max_seconds": 30})");
  std::string binary = LIGHTPLAN_BINARY;
  std::vector<std::string> argv = {binary, "sweep", exp.string(), "-o", out.string(), "--jobs", "2", "--quiet"};
  std::vector<char*> cargv;
  for (auto& a : argv) cargv.push_back(a.data());
  cargv.push_back(nullptr);
  pid_t pid = -1;
  ASSERT_EQ(posix_spawn(&pid, binary.c_str(), nullptr, nullptr, cargv.data(), environ), 0);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  auto both_running = [&] {
    int n = 0;
    if (!fs::exists(out / "runs")) return false;
    for (const auto& f : fs::directory_iterator(out / "runs"))
      n += f.path().extension() == ".h5" && attr(f.path(), "status") == "running" ? 1 : 0;
    return n == 2;
  };
  while (!both_running() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const auto sent = std::chrono::steady_clock::now();
  ::kill(pid, SIGTERM);
  int status = 0;
  ::waitpid(pid, &status, 0);
  EXPECT_LT(std::chrono::steady_clock::now() - sent, std::chrono::seconds(10));  // not the 30 s budget
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  for (const auto& s : index_strings(out / "index.h5", "/summary/status")) EXPECT_EQ(s, "stopped");
}

TEST_F(Sweep, ShardsPartitionTheRuns) {
  write_experiment(R"({"strategy.lambda_cre": [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7]})", R"("seeds": [1])");
  std::vector<std::string> all;
  for (int k = 1; k <= 3; ++k) {
    const auto r = sweep({"--list", "--shard", std::to_string(k) + "/3"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    for (const auto& l : lines(r.out)) {
      const int pos = std::stoi(l.substr(4, 4));
      EXPECT_EQ(pos % 3, k - 1) << l;
      all.push_back(l);
    }
  }
  EXPECT_EQ(all.size(), 7u);
  for (const char* bad : {"0/3", "4/3", "1/0", "a/b", "2", "1/3x"})
    expect_refused(sweep({"--list", "--shard", bad}), "--shard");
}

TEST_F(Sweep, RunsOneRunById) {
  write_experiment(R"({"strategy.lambda_cre": [0.2, 0.3]})", R"("seeds": [1])");
  const auto l = lines(sweep({"--list"}).out);
  const std::string id = l[1].substr(0, l[1].find('\t'));
  const auto r = sweep({"--run", id});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(out / "runs" / (id + ".h5")));
  int run_files = 0;
  for (const auto& f : fs::directory_iterator(out / "runs")) run_files += f.path().extension() == ".h5" ? 1 : 0;
  EXPECT_EQ(run_files, 1);
  expect_refused(sweep({"--run", "run-9999-00000000"}), "is not a run of");
}

TEST_F(Sweep, BadExperimentsAreRefusedInOneLine) {
  write_experiment("{}");
  expect_refused(sweep({}), "/grid = {}: is empty");
  write_experiment(R"({"strategy.lambda_cre": []})");
  expect_refused(sweep({}), "/grid/strategy.lambda_cre: must be a non-empty list");
  test::write_text(exp, R"({"guide": "missing.png", "grid": {"strategy.candidates": [2]}})");
  expect_refused(sweep({}), "missing.png\": no such file");
  test::write_text(exp, R"({"guide": "guide.png", "shapes": ["nope.glb"], "grid": {"strategy.candidates": [2]}})");
  expect_refused(sweep({}), "nope.glb\": no such file");
  test::write_text(exp, R"({"guide": "guide.png", "kind": "render", "grid": {"strategy.candidates": [2]}})");
  expect_refused(sweep({}), "/kind");
  expect_refused(test::run_cli({"sweep", (dir / "none.json").string()}), "none.json");
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(Sweep, RefusesAnIndexNamingMissingRunsAndRunFilesOfAnotherSchema) {
  write_experiment(R"({"strategy.lambda_cre": [0.3]})", R"("seeds": [1])");
  ASSERT_EQ(sweep({}).exit_code, 0);
  const std::string id = index_strings(out / "index.h5", "/summary/id").at(0);
  const fs::path run = out / "runs" / (id + ".h5");
  fs::copy_file(run, dir / "keep.h5");
  fs::remove(run);
  expect_refused(sweep({"--check"}), id + " names runs/" + id + ".h5, which is missing");
  fs::copy_file(dir / "keep.h5", run);
  {
    Handle f(H5Fopen(run.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
    ASSERT_GE(f.get(), 0);
    h5::set_int_attribute(f, "schema_version", 99);
  }
  expect_refused(sweep({"--index-only"}), "schema_version 99");
}

}  // namespace
}  // namespace lp
