// A layered scene end to end, as an artist runs it: `optimize` records every layer in one run
// file, `animate` composites them with their own motion and blur, `export` takes one layer; bad
// layers are one line, exit code 2, nothing written.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <hdf5.h>

#include <cmath>
#include <vector>

#include "framework/core/error.h"
#include "framework/core/json_reader.h"
#include "framework/track/hdf5_util.h"
#include "framework/track/run_pattern.h"
#include "tests/support/test_support.h"

namespace lp {
namespace {

namespace fs = std::filesystem;
using h5::Handle;
using ::testing::HasSubstr;
using ::testing::StartsWith;

std::string pgm(int w, int h, bool disk) {
  std::string s = "P5 " + std::to_string(w) + " " + std::to_string(h) + " 255\n";
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool on = disk ? (x - w / 2) * (x - w / 2) + (y - h / 2) * (y - h / 2) < w * w / 9 : std::abs(y - h / 3) < h / 8;
      s += static_cast<char>(on ? 255 : 0);
    }
  return s;
}

std::vector<double> read_doubles(hid_t file, const std::string& name) {
  Handle d(H5Dopen2(file, name.c_str(), H5P_DEFAULT), H5Dclose);
  if (d < 0) return {};
  Handle space(H5Dget_space(d), H5Sclose);
  std::vector<double> v(static_cast<std::size_t>(H5Sget_simple_extent_npoints(space)));
  if (!v.empty()) H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
  return v;
}

double double_attribute(hid_t obj, const char* name) {
  Handle a(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
  double v = NAN;
  H5Aread(a, H5T_NATIVE_DOUBLE, &v);
  return v;
}

std::int64_t int_attribute(hid_t obj, const char* name) {
  Handle a(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
  std::int64_t v = -1;
  H5Aread(a, H5T_NATIVE_INT64, &v);
  return v;
}

class LayersCli : public ::testing::Test {
 protected:
  void SetUp() override {
    test::write_text(dir / "g1.pgm", pgm(72, 48, true));
    test::write_text(dir / "g2.pgm", pgm(72, 48, false));
    scene = Json::parse(R"({
      "seed": 5, "guide": "g1.pgm", "shapes": ["builtin:circle"],
      "strategy": {"type": "cell_heuristic", "cell_size": 8},
      "stop": {"max_iterations": 25, "max_seconds": 0},
      "track": {"preview": false},
      "frames": {"mask": true},
      "blur": {"distance_px": 200},
      "layers": [
        {"name": "far"},
        {"name": "near", "guide": "g2.pgm", "shapes": ["builtin:leaf", "builtin:square"], "blur": {"distance_px": 80},
         "animation": {"instance": {"offset": 4}}}
      ]})");
    write_scene();
  }
  void write_scene() { test::write_text(config, scene.dump(2)); }
  test::CliResult optimize(const std::string& out, const std::vector<std::string>& extra = {}) {
    std::vector<std::string> a = {"optimize", config.string(), "--quiet", "-o", (dir / out).string()};
    a.insert(a.end(), extra.begin(), extra.end());
    return test::run_cli(a);
  }
  void expect_refused(const std::vector<std::string>& args, const std::string& expect) {
    const int before = test::count_files(dir.path());
    const test::CliResult r = test::run_cli(args);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_THAT(r.err, StartsWith("lightplan: error: "));
    EXPECT_THAT(r.err, HasSubstr(expect));
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(test::count_files(dir.path()), before) << "something was written";
  }
  test::TempDir dir;
  fs::path config = dir / "scene.json";
  Json scene;
};

TEST_F(LayersCli, OptimizeRecordsEveryLayerInOneRunFile) {
  const auto r = optimize("run.h5");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("layer far: "));
  EXPECT_THAT(r.out, HasSubstr("layer near: "));
  for (const char* f : {"run.h5", "run.far.pattern.json", "run.near.pattern.json", "run.png"})
    EXPECT_TRUE(fs::exists(dir / f)) << f;
  EXPECT_FALSE(fs::exists(dir / "run.pattern.json"));

  Handle file(H5Fopen((dir / "run.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  ASSERT_GE(file.get(), 0);
  EXPECT_EQ(int_attribute(file, "schema_version"), 3);
  EXPECT_EQ(int_attribute(file, "layers"), 2);
  EXPECT_EQ(h5::get_string_attribute(file, "layer_names"), R"(["far","near"])");
  EXPECT_EQ(h5::get_string_attribute(file, "status"), "done");
  double z_sum = 0.0;
  for (int k = 0; k < 2; ++k) {
    Handle g(H5Gopen2(file, ("/layers/" + std::to_string(k)).c_str(), H5P_DEFAULT), H5Gclose);
    ASSERT_GE(g.get(), 0);
    EXPECT_EQ(h5::get_string_attribute(g, "name"), k == 0 ? "far" : "near");
    EXPECT_EQ(h5::get_string_attribute(g, "status"), "done");
    EXPECT_EQ(int_attribute(g, "schema_version"), 2);  // each layer is laid out like a flat run
    EXPECT_THAT(h5::get_string_attribute(g, "guide_path"), HasSubstr(k == 0 ? "g1.pgm" : "g2.pgm"));
    const auto z = read_doubles(file, "/layers/" + std::to_string(k) + "/iterations/z_reference");
    EXPECT_EQ(z.size(), 25u);
    EXPECT_LT(z.back(), z.front());
    EXPECT_DOUBLE_EQ(double_attribute(g, "z_final"), z.back());
    z_sum += z.back();
  }
  EXPECT_DOUBLE_EQ(double_attribute(file, "z_final"), z_sum / 2);
  EXPECT_EQ(read_doubles(file, "/iterations/z_reference").size(), 0u);  // nothing flat at the root

  const auto layers = load_run_layers(dir / "run.h5");
  ASSERT_EQ(layers.size(), 2u);
  EXPECT_EQ(layers[1].name, "near");
  EXPECT_EQ(layers[1].pattern.shapes.size(), 2u);
  EXPECT_EQ(layers[0].pattern.width, 72);
  EXPECT_EQ(load_run_layer(dir / "run.h5", "1").name, "near");
  EXPECT_THROW(load_run_pattern(dir / "run.h5"), InputError);
}

TEST_F(LayersCli, SameSeedSameCurvesAtOneAndTwoThreads) {
  ASSERT_EQ(optimize("a.h5", {"--threads", "1"}).exit_code, 0);
  ASSERT_EQ(optimize("b.h5", {"--threads", "2"}).exit_code, 0);
  Handle a(H5Fopen((dir / "a.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  Handle b(H5Fopen((dir / "b.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  for (const char* d : {"/layers/0/iterations/z_candidates", "/layers/1/iterations/z_candidates"}) {
    const auto za = read_doubles(a, d);
    EXPECT_FALSE(za.empty());
    EXPECT_EQ(za, read_doubles(b, d)) << d;
  }
  EXPECT_NE(read_doubles(a, "/layers/0/iterations/z_reference"), read_doubles(a, "/layers/1/iterations/z_reference"));
}

TEST_F(LayersCli, AnimateCompositesTheLayersAndRecordsEachOnesFidelity) {
  ASSERT_EQ(optimize("run.h5").exit_code, 0);
  const auto r = test::run_cli({"animate", (dir / "run.h5").string(), config.string(), "--frames", "4", "-o",
                                (dir / "out").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("in 2 layers"));
  for (int f = 1; f <= 4; ++f) EXPECT_TRUE(fs::exists(dir / "out" / ("frame.000" + std::to_string(f) + ".png"))) << f;
  Handle anim(H5Fopen((dir / "out" / "animation.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  ASSERT_GE(anim.get(), 0);
  const auto z0 = read_doubles(anim, "/animation/layers/0/z_frame"), z1 = read_doubles(anim, "/animation/layers/1/z_frame");
  const auto mean = read_doubles(anim, "/animation/z_frame");
  ASSERT_EQ(z0.size(), 4u);
  ASSERT_EQ(z1.size(), 4u);
  ASSERT_EQ(mean.size(), 4u);
  for (int f = 0; f < 4; ++f) EXPECT_DOUBLE_EQ(mean[f], (z0[f] + z1[f]) / 2);
  Handle l1(H5Gopen2(anim, "/animation/layers/1", H5P_DEFAULT), H5Gclose);
  EXPECT_EQ(h5::get_string_attribute(l1, "name"), "near");
  Handle run(H5Fopen((dir / "run.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  EXPECT_EQ(read_doubles(run, "/animation/layers/1/z_frame"), z1);
}

TEST_F(LayersCli, ExportTakesOneLayer) {
  ASSERT_EQ(optimize("run.h5").exit_code, 0);
  const auto r = test::run_cli({"export", (dir / "run.h5").string(), config.string(), "--layer", "near", "--frames", "3",
                                "-o", (dir / "near.glb").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "near.glb"));
  expect_refused({"export", (dir / "run.h5").string(), "-o", (dir / "x.glb").string()}, "is a layered run (layers: far, near)");
  expect_refused({"export", (dir / "run.h5").string(), "--layer", "mid", "-o", (dir / "x.glb").string()}, "has no layer 'mid'");
  expect_refused({"export", (dir / "run.h5").string(), config.string(), "-o", (dir / "x.glb").string()},
                 "give --layer NAME");
  test::write_text(dir / "plain.json", "{}");
  expect_refused({"export", (dir / "run.h5").string(), (dir / "plain.json").string(), "--layer", "near", "-o",
                  (dir / "x.glb").string()},
                 "--layer: near: " + (dir / "plain.json").string() + " has no \"layers\"");
  expect_refused({"export", (dir / "run.far.pattern.json").string(), "--layer", "far", "-o", (dir / "x.glb").string()},
                 "is a pattern file, not a layered run");
}

TEST_F(LayersCli, BadLayersAreRefusedBeforeAnythingIsWritten) {
  scene["layers"][1]["shapes"] = Json::array();
  write_scene();
  expect_refused({"optimize", config.string(), "--quiet", "-o", (dir / "run.h5").string()},
                 "scene.json /layers/1: /shapes = []: must be a non-empty list");
  scene["layers"][1]["shapes"] = {"builtin:leaf"};
  scene["layers"][1]["size"] = {8, 8};
  write_scene();
  expect_refused({"optimize", config.string(), "--quiet", "-o", (dir / "run.h5").string()},
                 "/layers/1/size: is scene-wide");
  scene["layers"][1].erase("size");
  scene["layers"][1]["guide"] = "missing.png";
  write_scene();
  expect_refused({"optimize", config.string(), "--quiet", "-o", (dir / "run.h5").string()}, "missing.png");
}

TEST_F(LayersCli, AnimateRefusesMismatchedLayersAndBadLayerBlur) {
  ASSERT_EQ(optimize("run.h5").exit_code, 0);
  const fs::path plain = dir / "plain.json";
  test::write_text(plain, R"({"frames": {"mask": true}})");
  const std::string run = (dir / "run.h5").string(), out = (dir / "out").string();
  expect_refused({"animate", run, plain.string(), "--frames", "2", "-o", out}, "is a layered run (layers: far, near)");
  expect_refused({"animate", (dir / "run.far.pattern.json").string(), config.string(), "--frames", "2", "-o", out},
                 "/layers: the config has 2 layers");
  expect_refused({"animate", run, config.string(), "--frames", "2", "-o", out, "--guide", (dir / "g1.pgm").string()},
                 "--guide: a layered scene takes each layer's guide");
  Json renamed = scene;
  renamed["layers"][1]["name"] = "close";
  test::write_text(dir / "renamed.json", renamed.dump());
  expect_refused({"animate", run, (dir / "renamed.json").string(), "--frames", "2", "-o", out},
                 "the config's layers (far, close) are not the run's (far, near)");
  Json bad = scene;
  bad["layers"][1]["blur"] = {{"distance_px", -5}};
  test::write_text(dir / "bad.json", bad.dump());
  expect_refused({"animate", run, (dir / "bad.json").string(), "--frames", "2", "-o", out}, "/layers/1: /blur/distance_px");
  bad["layers"][1]["blur"] = {{"filter_image", "nowhere.png"}};
  test::write_text(dir / "bad.json", bad.dump());
  expect_refused({"animate", run, (dir / "bad.json").string(), "--frames", "2", "-o", out}, "nowhere.png");
  bad["layers"][1]["blur"] = nullptr;
  bad["layers"][1]["animation"] = {{"fps", 24}};
  test::write_text(dir / "bad.json", bad.dump());
  expect_refused({"animate", run, (dir / "bad.json").string(), "--frames", "2", "-o", out},
                 "/animation/fps = 24: every layer must run at the first's 30 fps");
}

}  // namespace
}  // namespace lp
