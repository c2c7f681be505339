// `lightplan optimize` with the issue #4 strategies: bad input (exit 2, one line) and the run file
// of a pipeline (stage column, /stages, Ceres' log) and of annealing (temperature column).
#include <gtest/gtest.h>

#include <hdf5.h>

#include <algorithm>
#include <cmath>

#include "framework/track/hdf5_read.h"
#include "framework/track/hdf5_util.h"
#include "tests/support/test_support.h"

namespace lp {
namespace {

namespace fs = std::filesystem;
using h5::Handle;

template <class T>
std::vector<T> read_all(hid_t file, const char* name, hid_t mem_type) {
  Handle ds(H5Dopen2(file, name, H5P_DEFAULT), H5Dclose);
  if (ds.get() < 0) return {};
  Handle space(H5Dget_space(ds), H5Sclose);
  std::vector<T> v(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
  if (!v.empty()) H5Dread(ds, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  return v;
}

struct StrategyCli : ::testing::Test {
  test::TempDir dir;
  fs::path config = dir / "config.json";
  std::vector<std::string> args(const std::string& json, const std::vector<std::string>& extra = {}) {
    test::write_text(config, json);
    std::vector<std::string> a = {"optimize",
                                  config.string(),
                                  "--guide",
                                  (test::source_dir() / "experiments/assets/strokes.png").string(),
                                  "--size",
                                  "128x96",
                                  "--quiet",
                                  "-o",
                                  (dir / "run.h5").string()};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }
  void expect_refused(const std::string& json, const std::string& expect, const std::vector<std::string>& extra = {}) {
    const test::CliResult r = test::run_cli(args(json, extra));
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(r.err.rfind("lightplan: error: ", 0), 0u) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_NE(r.err.find(expect), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(dir / "run.h5"));
  }
};

TEST_F(StrategyCli, BadStrategiesAreRefusedWithOneLine) {
  expect_refused("{}", "/strategy/type = \"tabu\": unknown strategy", {"--strategy", "tabu"});
  expect_refused(R"({"strategy": [{"type": "cell_heuristic", "max_seconds": 1}, {"type": "random_search"}]})",
                 "/strategy/1: stage \"random_search\" has no budget");
  expect_refused(R"({"strategy": {"type": "simulated_annealing", "schedule": {"t0": -0.5}}})",
                 "/strategy/schedule/t0 = -0.5: must be > 0");
  expect_refused(R"({"strategy": {"type": "simulated_annealing", "schedule": {"cooling": 1.5}}})",
                 "/strategy/schedule/cooling = 1.5: must be in (0, 1)");
  expect_refused(R"({"strategy": {"type": "ceres_refine", "solver": {"function_tolerance": -1}}})",
                 "/strategy/solver: Ceres rejects these options: ");
  expect_refused(R"({"strategy": [{"type": "ceres_refine"}]})", "--strategy", {"--strategy", "random_search"});
}

TEST_F(StrategyCli, ABadLocalSearchStartMixSplitOrScreenNamesItsFieldAndWritesNothing) {
  expect_refused(R"({"strategy": {"type": "local_search", "start": "halftone"}})", "config.json: /strategy/start");
  expect_refused("{}", "--set strategy.start=halftone: /strategy/start", {"--set", "strategy.start=halftone"});
  expect_refused(R"({"strategy": {"type": "local_search", "mix": "learned"}})", "config.json: /strategy/mix");
  expect_refused("{}", "--set strategy.mix=1: /strategy/mix", {"--set", "strategy.mix=1"});
  expect_refused(R"({"strategy": {"type": "local_search", "split": 1.5}})",
                 "config.json: /strategy/split = 1.5: must be a share in [0, 1]");
  expect_refused(R"({"strategy": {"type": "local_search", "screen": "yes"}})",
                 "config.json: /strategy/screen = \"yes\": must be true or false, not a string");
  expect_refused("{}", "--set strategy.screen=2: /strategy/screen = 2: must be true or false",
                 {"--set", "strategy.screen=2"});
  // Nothing beside the config: no run file, pattern, preview or temporary.
  std::vector<std::string> left;
  for (const auto& e : fs::directory_iterator(dir.path())) left.push_back(e.path().filename().string());
  EXPECT_EQ(left, std::vector<std::string>{"config.json"});
}

TEST_F(StrategyCli, PipelineRunFileHasStagesAndCeresLog) {
  const auto r = test::run_cli(args(R"({"strategy": [{"type": "cell_heuristic", "cell_size": 16, "scale_min": 4,
      "scale_max": 14, "max_iterations": 25}, {"type": "ceres_refine"}]})"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  Handle f(H5Fopen((dir / "run.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  ASSERT_GE(f.get(), 0);
  EXPECT_EQ(h5::get_string_attribute(f, "strategy"), "cell_heuristic+ceres_refine");
  EXPECT_EQ(h5::get_string_attribute(f, "status"), "done");
  const auto stage = read_all<std::int32_t>(f, "/iterations/stage", H5T_NATIVE_INT32);
  ASSERT_EQ(stage.size(), 26u);
  EXPECT_EQ(stage[24], 0);
  EXPECT_EQ(stage[25], 1);
  EXPECT_EQ(read_all<std::int64_t>(f, "/stages/first_iteration", H5T_NATIVE_INT64), (std::vector<std::int64_t>{0, 25}));
  Handle s1(H5Gopen2(f, "/stages/1", H5P_DEFAULT), H5Gclose);
  EXPECT_EQ(h5::get_string_attribute(s1, "type"), "ceres_refine");
  EXPECT_FALSE(read_all<double>(f, "/stages/1/ceres/cost", H5T_NATIVE_DOUBLE).empty());
  const auto zref = h5::read_iteration_column(f, "", "z_reference");
  EXPECT_LE(zref[25], zref[24]);  // the refinement is kept only if z did not rise
}

TEST_F(StrategyCli, AnnealingRecordsTemperature) {
  const auto r = test::run_cli(
      args(R"({"strategy": {"type": "simulated_annealing", "schedule": {"t0": 0.001}}})", {"--max-iterations", "30"}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  Handle f(H5Fopen((dir / "run.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  const auto t = read_all<double>(f, "/iterations/temperature", H5T_NATIVE_DOUBLE);
  ASSERT_EQ(t.size(), 30u);
  EXPECT_DOUBLE_EQ(t[0], 0.001);
  EXPECT_LT(t[29], t[0]);
}

}  // namespace
}  // namespace lp
