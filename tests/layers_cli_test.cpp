// A layered scene end to end, as an artist runs it: `optimize` records every layer in one run
// file, `animate` composites them with their own motion and blur, `export` writes them into one
// scene (or the one named); a run stopped before a layer goes on with the finished ones; bad
// layers are one line, exit code 2, nothing written.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <hdf5.h>

#include <cmath>
#include <vector>

#include "framework/core/error.h"
#include "framework/core/json_reader.h"
#include "framework/track/hdf5_read.h"
#include "framework/track/hdf5_util.h"
#include "framework/track/run_pattern.h"
#include "tests/support/gltf_reproject.h"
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
      const bool on =
          disk ? (x - w / 2) * (x - w / 2) + (y - h / 2) * (y - h / 2) < w * w / 9 : std::abs(y - h / 3) < h / 8;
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
  EXPECT_EQ(int_attribute(file, "schema_version"), 4);
  EXPECT_EQ(int_attribute(file, "layers"), 2);
  EXPECT_EQ(h5::get_string_attribute(file, "layer_names"), R"(["far","near"])");
  EXPECT_EQ(h5::get_string_attribute(file, "status"), "done");
  double z_sum = 0.0;
  for (int k = 0; k < 2; ++k) {
    Handle g(H5Gopen2(file, ("/layers/" + std::to_string(k)).c_str(), H5P_DEFAULT), H5Gclose);
    ASSERT_GE(g.get(), 0);
    EXPECT_EQ(h5::get_string_attribute(g, "name"), k == 0 ? "far" : "near");
    EXPECT_EQ(h5::get_string_attribute(g, "status"), "done");
    EXPECT_EQ(int_attribute(g, "schema_version"), 4);  // each layer is laid out like a flat run
    EXPECT_THAT(h5::get_string_attribute(g, "guide_path"), HasSubstr(k == 0 ? "g1.pgm" : "g2.pgm"));
    const auto z = h5::read_iteration_column(file, "/layers/" + std::to_string(k), "z_reference");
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
  for (const char* d : {"/layers/0/iterations/z_candidates_sum", "/layers/1/iterations/z_candidates_sum"}) {
    const auto za = read_doubles(a, d);
    EXPECT_FALSE(za.empty());
    EXPECT_EQ(za, read_doubles(b, d)) << d;
  }
  EXPECT_NE(h5::read_iteration_column(a, "/layers/0", "z_reference"),
            h5::read_iteration_column(a, "/layers/1", "z_reference"));
}

TEST_F(LayersCli, AnimateCompositesTheLayersAndRecordsEachOnesFidelity) {
  ASSERT_EQ(optimize("run.h5").exit_code, 0);
  const auto r = test::run_cli(
      {"animate", (dir / "run.h5").string(), config.string(), "--frames", "4", "-o", (dir / "out").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("in 2 layers"));
  for (int f = 1; f <= 4; ++f) EXPECT_TRUE(fs::exists(dir / "out" / ("frame.000" + std::to_string(f) + ".png"))) << f;
  Handle anim(H5Fopen((dir / "out" / "animation.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  ASSERT_GE(anim.get(), 0);
  const auto z0 = read_doubles(anim, "/animation/layers/0/z_frame"),
             z1 = read_doubles(anim, "/animation/layers/1/z_frame");
  const auto mean = read_doubles(anim, "/animation/z_frame");
  ASSERT_EQ(z0.size(), 4u);
  ASSERT_EQ(z1.size(), 4u);
  ASSERT_EQ(mean.size(), 4u);
  for (int f = 0; f < 4; ++f) EXPECT_DOUBLE_EQ(mean[f], (z0[f] + z1[f]) / 2);
  Handle l1(H5Gopen2(anim, "/animation/layers/1", H5P_DEFAULT), H5Gclose);
  EXPECT_EQ(h5::get_string_attribute(l1, "name"), "near");
  Handle run(H5Fopen((dir / "run.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  EXPECT_LE(H5Lexists(run, "/animation", H5P_DEFAULT), 0);  // the run is input: its record is out/animation.h5
}

TEST_F(LayersCli, ExportWritesEveryLayerIntoOneSceneOrTheOneNamed) {
  ASSERT_EQ(optimize("run.h5").exit_code, 0);
  const auto all = load_run_layers(dir / "run.h5");
  const auto r = test::run_cli({"export", (dir / "run.h5").string(), config.string(), "--frames", "3", "-o",
                                (dir / "scene.glb").string(), "--points", (dir / "pts").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("in 2 layers"));
  const tinygltf::Model m = test::read_gltf_model(dir / "scene.glb");
  const std::size_t n0 = all[0].pattern.instances.size(), n1 = all[1].pattern.instances.size();
  ASSERT_EQ(m.nodes.size(), n0 + n1 + 3);  // the instances, a node per layer, the camera
  const tinygltf::Node& far = m.nodes[n0 + n1];
  const tinygltf::Node& near = m.nodes[n0 + n1 + 1];
  EXPECT_EQ(far.name, "far");
  EXPECT_EQ(near.name, "near");
  ASSERT_EQ(far.children.size(), n0);
  ASSERT_EQ(near.children.size(), n1);
  EXPECT_EQ(m.nodes[near.children[0]].name, "near/instance_00000");
  EXPECT_EQ(m.scenes[0].nodes, (std::vector<int>{static_cast<int>(n0 + n1), static_cast<int>(n0 + n1 + 1),
                                                 static_cast<int>(n0 + n1 + 2)}));
  ASSERT_EQ(m.animations.size(), 1u);
  EXPECT_EQ(m.animations[0].channels.size(), 3 * (n0 + n1));
  // near's shapes follow far's one in the scene's shape numbering.
  const std::string csv = test::read_text(dir / "pts.0001.csv");
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), static_cast<long>(n0 + n1 + 1));
  EXPECT_THAT(m.meshes[m.nodes[near.children[0]].mesh].name,
              StartsWith("shape" + std::to_string(1 + all[1].pattern.instances[0].shape) + "_"));

  const auto one = test::run_cli({"export", (dir / "run.h5").string(), config.string(), "--layer", "near", "--frames",
                                  "3", "-o", (dir / "near.glb").string()});
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(test::read_gltf_model(dir / "near.glb").nodes.size(), n1 + 2);
  // A still scene needs no config.
  ASSERT_EQ(test::run_cli({"export", (dir / "run.h5").string(), "-o", (dir / "still.glb").string()}).exit_code, 0);
  expect_refused({"export", (dir / "run.h5").string(), "--frames", "2", "-o", (dir / "x.glb").string()},
                 "is a layered run: its motion comes from the layered config");
  expect_refused({"export", (dir / "run.h5").string(), "--layer", "mid", "-o", (dir / "x.glb").string()},
                 "has no layer 'mid'");
  test::write_text(dir / "plain.json", "{}");
  expect_refused({"export", (dir / "run.h5").string(), (dir / "plain.json").string(), "--layer", "near", "-o",
                  (dir / "x.glb").string()},
                 "--layer: near: " + (dir / "plain.json").string() + " has no \"layers\"");
  expect_refused({"export", (dir / "run.h5").string(), (dir / "plain.json").string(), "-o", (dir / "x.glb").string()},
                 "plain.json: has no \"layers\", but " + (dir / "run.h5").string() + " is a layered run");
  expect_refused({"export", (dir / "run.far.pattern.json").string(), "--layer", "far", "-o", (dir / "x.glb").string()},
                 "is a pattern file, not a layered run");
}

// A run stopped before its last layer: animate and export go on with the finished layers and
// say which are missing, in one warning line.
TEST_F(LayersCli, UnfinishedLayersAreLeftOutWithAWarning) {
  ASSERT_EQ(optimize("run.h5").exit_code, 0);
  {
    // Make it look like a run that never began its second layer (as a killed run's file is).
    Handle f(H5Fopen((dir / "run.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
    ASSERT_GE(H5Ldelete(f, "/layers/1", H5P_DEFAULT), 0);
  }
  const auto a = test::run_cli(
      {"animate", (dir / "run.h5").string(), config.string(), "--frames", "2", "-o", (dir / "out").string()});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_THAT(a.err, HasSubstr("warning: " + (dir / "run.h5").string() +
                               ": layer near not finished (the run stopped first); animating far only"));
  EXPECT_EQ(a.err.find("lightplan: "), a.err.rfind("lightplan: ")) << a.err;  // one line (the progress line aside)
  EXPECT_THAT(a.out, HasSubstr("in 1 layer,"));
  const auto e = test::run_cli(
      {"export", (dir / "run.h5").string(), config.string(), "--frames", "2", "-o", (dir / "s.glb").string()});
  ASSERT_EQ(e.exit_code, 0) << e.err;
  EXPECT_THAT(e.err, HasSubstr("layer near not finished (the run stopped first); exporting far only"));
  EXPECT_EQ(test::read_gltf_model(dir / "s.glb").nodes.back().name, "camera");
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
  expect_refused({"animate", run, (dir / "bad.json").string(), "--frames", "2", "-o", out},
                 "/layers/1: /blur/distance_px");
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
