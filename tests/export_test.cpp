// lightplan export: the 3D frame, the glTF scene's structure and animation keys read back with
// tinygltf, the reprojection through the file's camera reproducing the render's z, the
// point-cloud CSV, and the command's bad inputs.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "framework/export/gltf_export.h"
#include "framework/export/point_cloud.h"
#include "framework/objective/mean_abs_difference.h"
#include "framework/render/raster.h"
#include "tests/support/gltf_reproject.h"
#include "tests/support/random_pattern.h"
#include "tests/support/test_support.h"

namespace lp {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

Eigen::Affine3d node_matrix(const NodeTrs& n) {
  const Eigen::Quaterniond q(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);
  return Eigen::Translation3d(n.translation[0], n.translation[1], n.translation[2]) * q *
         Eigen::Scaling(n.scale[0], n.scale[1], n.scale[2]);
}

// One pattern through the one export path (what the command runs); returns the bytes written.
std::uintmax_t export_one(const Pattern& base, const ShapeSet& shapes, PoseSequence* poses, const SceneFrame& frame,
                          const fs::path& out, GltfContainer container, GltfSceneInfo* info = nullptr,
                          const std::function<void(const FrameKeys&)>& on_frame = {}) {
  return export_gltf_scene({ExportLayer{"", &base, &shapes, poses}}, frame, out, container, on_frame,
                           std::size_t{1} << 30, info);
}

TEST(ExportFrame, NodeThroughOrthographicCameraIsTheRasterizersScreenMap) {
  const Pattern p = test::random_pattern(320, 200, 50, 5, 60, 11);
  const SceneFrame frame{p.width, p.height, 0.0125};
  for (const Instance& in : p.instances) {
    const InstanceTransform t = instance_transform(in);
    const Eigen::Affine3d world = node_matrix(node_trs(in, frame));
    for (const Eigen::Vector3d& v : {Eigen::Vector3d(0.5, 0.2, -0.1), Eigen::Vector3d(-0.3, 0.4, 0.45)}) {
      const Eigen::Vector3d w = world * v;
      const Eigen::Vector2d screen(w.x() / frame.metres_per_pixel + 0.5 * p.width,
                                   0.5 * p.height - w.y() / frame.metres_per_pixel);
      const Eigen::Vector2d expect = t.linear * v + t.offset;
      EXPECT_NEAR((screen - expect).norm(), 0.0, 1e-9);
    }
  }
}

TEST(ExportFrame, QuaternionsKeepTheirHemisphereFromKeyToKey) {
  Instance in;
  NodeTrs prev;
  const SceneFrame frame{10, 10, 1.0};
  for (int k = 0; k <= 72; ++k) {  // two full turns: q and -q alternate unless flipped back
    in.rotation = {0.0, 0.0, 10.0 * k};
    const NodeTrs n = node_trs(in, frame, k ? &prev : nullptr);
    if (k) {
      double dot = 0;
      for (int c = 0; c < 4; ++c) dot += n.rotation[c] * prev.rotation[c];
      EXPECT_GT(dot, 0.9) << "key " << k;
    }
    prev = n;
  }
  EXPECT_GE(node_trs(in, frame).rotation[3], 0.0);  // without a previous key: w >= 0
}

TEST(ExportFrame, ColoursGoThroughTheSrgbEotf) {
  EXPECT_FLOAT_EQ(srgb_to_linear(0.0f), 0.0f);
  EXPECT_FLOAT_EQ(srgb_to_linear(1.0f), 1.0f);
  EXPECT_NEAR(srgb_to_linear(0.5f), 0.214041, 1e-6);
  EXPECT_NEAR(srgb_to_linear(0.04f), 0.04 / 12.92, 1e-9);
}

const char* kPattern = R"({"width": 64, "height": 48, "shapes": ["builtin:square", "builtin:circle"],
  "instances": [{"x": 16, "y": 16, "scale": 16, "rotation": [0, 0, 90], "color": [1, 0, 0]},
                {"x": 44, "y": 30, "scale": 20, "shape": 1, "color": [0, 0, 1]},
                {"x": 30, "y": 10, "scale": 8, "shape": 1, "color": [1, 0, 0]}]})";

TEST(ExportGltf, StaticSceneHasOneNodePerInstanceAndAnOrthographicCamera) {
  test::TempDir dir;
  test::write_text(dir / "p.json", kPattern);
  const auto r = test::run_cli(
      {"export", (dir / "p.json").string(), "-o", (dir / "s.glb").string(), "--metres-per-pixel", "0.01"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const tinygltf::Model m = test::read_gltf_model(dir / "s.glb");
  ASSERT_EQ(m.nodes.size(), 4u);      // three instances and the camera
  EXPECT_EQ(m.meshes.size(), 3u);     // (square, red), (circle, blue), (circle, red)
  EXPECT_EQ(m.materials.size(), 2u);  // red, blue
  EXPECT_TRUE(m.animations.empty());
  const tinygltf::Node& n0 = m.nodes[0];
  EXPECT_EQ(n0.name, "instance_00000");
  EXPECT_THAT(n0.translation,
              ::testing::Pointwise(::testing::DoubleNear(1e-12), std::vector<double>{-0.16, 0.08, 0.0}));
  const double h = std::sqrt(0.5);
  EXPECT_THAT(n0.rotation, ::testing::Pointwise(::testing::DoubleNear(1e-12), std::vector<double>{0, 0, h, h}));
  EXPECT_THAT(n0.scale, ::testing::Pointwise(::testing::DoubleNear(1e-12), std::vector<double>{0.16, 0.16, 0.16}));
  EXPECT_EQ(m.meshes[n0.mesh].primitives[0].material, 0);
  EXPECT_EQ(m.nodes[2].mesh != m.nodes[1].mesh, true);  // same shape, other colour: another mesh...
  EXPECT_EQ(m.meshes[m.nodes[2].mesh].primitives[0].attributes.at("POSITION"),
            m.meshes[m.nodes[1].mesh].primitives[0].attributes.at("POSITION"));  // ...over the same geometry
  const auto& red = m.materials[0].pbrMetallicRoughness.baseColorFactor;
  EXPECT_THAT(red, ::testing::ElementsAre(1.0, 0.0, 0.0, 1.0));
  const tinygltf::Node& cn = m.nodes[3];
  ASSERT_EQ(cn.camera, 0);
  EXPECT_EQ(m.cameras[0].type, "orthographic");
  EXPECT_DOUBLE_EQ(m.cameras[0].orthographic.xmag, 0.32);
  EXPECT_DOUBLE_EQ(m.cameras[0].orthographic.ymag, 0.24);
  ASSERT_EQ(cn.translation.size(), 3u);
  const double reach = 0.20 * std::sqrt(3.0) / 2;  // the largest instance's farthest vertex
  EXPECT_LT(m.cameras[0].orthographic.znear, cn.translation[2] - reach);
  EXPECT_GT(m.cameras[0].orthographic.zfar, cn.translation[2] + reach);
  EXPECT_EQ(m.scenes.at(m.defaultScene).nodes.size(), 4u);
}

TEST(ExportGltf, AnimationHasOneKeyPerFrameMatchingThePoseSource) {
  const Pattern base = test::random_pattern(200, 150, 7, 10, 40, 5);
  const ShapeSet shapes = test::builtin_shapes();
  const SceneFrame frame{base.width, base.height, 0.02};
  const int frames = 12;
  test::TempDir dir;
  for (const auto& [name, container] :
       std::vector<std::pair<std::string, GltfContainer>>{{"a.glb", GltfContainer::Glb},
                                                          {"a.gltf", GltfContainer::GltfEmbedded},
                                                          {"b.gltf", GltfContainer::GltfExternal}}) {
    SineMotion motion(base, frames, 24.0);
    export_one(base, shapes, &motion, frame, dir / name, container);
    const tinygltf::Model m = test::read_gltf_model(dir / name);
    ASSERT_EQ(m.animations.size(), 1u);
    const auto& anim = m.animations[0];
    ASSERT_EQ(anim.channels.size(), 3 * base.instances.size());
    const int time = anim.samplers[0].input;
    const auto times = test::accessor_floats(m, time);
    ASSERT_EQ(times.size(), static_cast<std::size_t>(frames));
    for (int k = 0; k < frames; ++k) EXPECT_FLOAT_EQ(times[k], static_cast<float>(k / 24.0));

    SineMotion again(base, frames, 24.0);
    std::vector<NodeTrs> prev(base.instances.size());
    Pattern pose;
    for (int k = 0; k < frames; ++k) {
      again.pose(k, pose);
      for (const auto& c : anim.channels) {
        const auto& s = anim.samplers[c.sampler];
        EXPECT_EQ(s.input, time);
        EXPECT_EQ(s.interpolation, "LINEAR");
        const auto keys = test::accessor_floats(m, s.output);
        const std::size_t i = static_cast<std::size_t>(c.target_node);
        const NodeTrs n = node_trs(pose.instances[i], frame, k ? &prev[i] : nullptr);
        const double* want = c.target_path == "translation" ? n.translation.data()
                             : c.target_path == "rotation"  ? n.rotation.data()
                                                            : n.scale.data();
        const int w = c.target_path == "rotation" ? 4 : 3;
        for (int j = 0; j < w; ++j) EXPECT_NEAR(keys[k * w + j], want[j], 1e-6) << c.target_path << " node " << i;
      }
      for (std::size_t i = 0; i < pose.instances.size(); ++i)
        prev[i] = node_trs(pose.instances[i], frame, k ? &prev[i] : nullptr);
    }
  }
}

TEST(ExportGltf, OneFrameIsStillAnAnimationWithOneKey) {
  const Pattern base = test::random_pattern(100, 100, 3, 10, 20, 2);
  const SceneFrame frame{base.width, base.height, 0.01};
  SineMotion motion(base, 1, 30.0);
  test::TempDir dir;
  const ShapeSet shapes = test::builtin_shapes();
  export_one(base, shapes, &motion, frame, dir / "one.glb", GltfContainer::Glb);
  const tinygltf::Model m = test::read_gltf_model(dir / "one.glb");
  ASSERT_EQ(m.animations.size(), 1u);
  EXPECT_EQ(m.accessors[m.animations[0].samplers[0].input].count, 1u);
  export_one(base, shapes, nullptr, frame, dir / "still.glb", GltfContainer::Glb);
  EXPECT_TRUE(test::read_gltf_model(dir / "still.glb").animations.empty());
}

// A guide with structure everywhere, so any misplaced pixel changes z.
Image stripes_guide(int w, int h) {
  Image g(w, h, 1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) g.at(x, y) = static_cast<float>(0.5 + 0.5 * std::sin(0.21 * x + 0.13 * y));
  return g;
}

TEST(ExportGltf, TheSceneThroughItsCameraReproducesTheRendersZ) {
  const Pattern p = test::random_pattern(240, 160, 120, 6, 40, 21);
  const ShapeSet shapes = test::builtin_shapes();
  RasterScratch scratch;
  const Image guide = stripes_guide(p.width, p.height);
  const auto original = render_mask(p, shapes, scratch);
  const double z = mean_abs_difference(guide, original);
  test::TempDir dir;
  for (const auto& [name, container] :
       std::vector<std::pair<std::string, GltfContainer>>{{"s.glb", GltfContainer::Glb},
                                                          {"s.gltf", GltfContainer::GltfEmbedded},
                                                          {"my scene.gltf", GltfContainer::GltfExternal}}) {
    const SceneFrame frame{p.width, p.height, 0.003};
    export_one(p, shapes, nullptr, frame, dir / name, container);
    const auto mask = test::reproject_gltf(dir / name, p.width, p.height);
    EXPECT_NEAR(mean_abs_difference(guide, mask), z, 1e-3) << name;
    // Stronger than z: float32 vertices may move a pixel centre across an edge, rarely.
    std::size_t differ = 0;
    for (std::size_t i = 0; i < mask.size(); ++i) differ += mask[i] != original[i];
    EXPECT_LE(differ, mask.size() / 2000) << name;
  }
  EXPECT_TRUE(fs::exists(dir / "my scene.bin"));  // named by the URI "my%20scene.bin"
  EXPECT_EQ(test::count_files(dir.path()), 4);    // no temporaries left
  for (const auto& e : fs::directory_iterator(dir.path())) EXPECT_FALSE(e.is_directory()) << e.path();
}

TEST(ExportGltf, SizeGrowsLinearlyWithInstancesAndFrames) {
  const ShapeSet shapes = test::builtin_shapes();
  test::TempDir dir;
  auto size_of = [&](int n, int frames) {
    const Pattern p = test::random_pattern(400, 300, n, 5, 30, 3);
    const SceneFrame frame{p.width, p.height, 0.01};
    SineMotion motion(p, frames, 30.0);
    GltfSceneInfo info;
    fs::remove(dir / "s.glb");
    const auto bytes = export_one(p, shapes, &motion, frame, dir / "s.glb", GltfContainer::Glb, &info);
    EXPECT_EQ(info.nodes, static_cast<std::size_t>(n) + 1);
    EXPECT_EQ(bytes, fs::file_size(dir / "s.glb"));
    return static_cast<double>(bytes);
  };
  // Equal steps in instances (or frames) add equal bytes: the geometry is a constant on top.
  const double a = size_of(100, 20), b = size_of(200, 20), c = size_of(300, 20);
  EXPECT_NEAR((c - b) / (b - a), 1.0, 0.02);
  const double d = size_of(200, 40), e = size_of(200, 60);
  EXPECT_NEAR((e - d) / (d - b), 1.0, 0.02);
}

TEST(ExportPoints, CsvRowsHoldTheGltfKeysUnderHoudiniNames) {
  const Pattern base = test::random_pattern(200, 150, 5, 10, 40, 8);
  const SceneFrame frame{base.width, base.height, 0.01};
  SineMotion motion(base, 3, 30.0);
  const ShapeSet shapes = test::builtin_shapes();
  const std::vector<ExportLayer> layers = {{"", &base, &shapes, &motion}};
  std::string csv;
  std::vector<float> t, r, sc;  // frame 2's keys as the .glb gets them
  test::TempDir dir;
  export_gltf_scene(
      layers, frame, dir / "s.glb", GltfContainer::Glb,
      [&](const FrameKeys& k) {
        if (k.frame != 2) return;
        csv = point_cloud_csv(point_cloud_rows(layers), k);
        t.assign(k.translation, k.translation + 3 * k.instances);
        r.assign(k.rotation, k.rotation + 4 * k.instances);
        sc.assign(k.scale, k.scale + 3 * k.instances);
      },
      1 << 30);
  const tinygltf::Model m = test::read_gltf_model(dir / "s.glb");
  const auto& anim = m.animations.at(0);
  EXPECT_EQ(test::accessor_floats(m, anim.samplers[0].output)[2 * 3], t[0]);  // instance 0's translation key 2
  EXPECT_EQ(test::accessor_floats(m, anim.samplers[1].output)[2 * 4 + 3], r[3]);
  std::stringstream ss(csv);
  std::string line;
  std::getline(ss, line);
  EXPECT_EQ(line, "id,shape,P[x],P[y],P[z],orient[x],orient[y],orient[z],orient[w],pscale,Cd[r],Cd[g],Cd[b]");
  for (std::size_t i = 0; i < base.instances.size(); ++i) {
    ASSERT_TRUE(std::getline(ss, line));
    std::vector<double> v;
    std::stringstream row(line);
    std::string cell;
    while (std::getline(row, cell, ',')) v.push_back(std::stod(cell));
    ASSERT_EQ(v.size(), 13u);
    EXPECT_EQ(v[0], static_cast<double>(i));
    EXPECT_EQ(v[1], base.instances[i].shape);
    for (int c = 0; c < 3; ++c) EXPECT_EQ(static_cast<float>(v[2 + c]), t[i * 3 + c]);
    for (int c = 0; c < 4; ++c) EXPECT_EQ(static_cast<float>(v[5 + c]), r[i * 4 + c]);
    EXPECT_EQ(static_cast<float>(v[9]), sc[i * 3]);
    EXPECT_EQ(static_cast<float>(v[10]), srgb_to_linear(base.instances[i].color[0]));
  }
  EXPECT_FALSE(std::getline(ss, line));
  EXPECT_EQ(point_cloud_path({"out/leaves", 1}, 0), fs::path("out/leaves.0001.csv"));
}

void expect_input_error(const test::CliResult& r, const std::string& what) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, StartsWith("lightplan: error: "));
  EXPECT_THAT(r.err, HasSubstr(what));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(ExportCli, WritesAnimationAndPointSequence) {
  test::TempDir dir;
  test::write_text(dir / "p.json", kPattern);
  test::write_text(dir / "c.json", R"({"export": {"motion": "test_sine", "points_start_number": 0}, "seed": 3})");
  const auto r = test::run_cli({"export", (dir / "p.json").string(), (dir / "c.json").string(), "--frames", "5",
                                "--fps", "25", "-o", (dir / "a.gltf").string(), "--points", (dir / "pts").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("5 frames at 25 fps"));
  for (int k = 0; k < 5; ++k) EXPECT_TRUE(fs::exists(dir / ("pts.000" + std::to_string(k) + ".csv")));
  const tinygltf::Model m = test::read_gltf_model(dir / "a.gltf");
  ASSERT_EQ(m.animations.size(), 1u);
  EXPECT_FLOAT_EQ(test::accessor_floats(m, m.animations[0].samplers[0].input).back(), 4.0f / 25.0f);
  // Existing outputs are kept without --force.
  const auto again = test::run_cli({"export", (dir / "p.json").string(), "-o", (dir / "a.gltf").string()});
  expect_input_error(again, "already exists");
}

TEST(ExportCli, BadInputsFailWithOneLineAndWriteNothing) {
  test::TempDir dir;
  test::write_text(dir / "p.json", kPattern);
  test::write_text(dir / "sine.json", R"({"export": {"motion": "test_sine"}})");
  test::write_text(dir / "bad.json", R"({"export": {"metres_per_pixel": -1}})");
  test::write_text(dir / "typo.json", R"({"export": {"metres_per_pxel": 0.1}})");
  test::write_text(
      dir / "gone.json",
      R"({"width": 64, "height": 48, "shapes": ["leaf.glb"], "instances": [{"x": 1, "y": 2, "scale": 3}]})");
  const std::string p = (dir / "p.json").string(), out = (dir / "s.glb").string();
  auto run = [&](std::vector<std::string> a) { return test::run_cli(a); };
  expect_input_error(run({"export", p, "-o", (dir / "p.json" / "s.glb").string()}), "p.json is not a folder");
  // A missing output folder is made only once the inputs are good: a bad one leaves none behind.
  expect_input_error(run({"export", p, "--frames", "x", "-o", (dir / "nope" / "s.glb").string()}), "--frames");
  EXPECT_FALSE(fs::exists(dir / "nope"));
  expect_input_error(run({"export", p, (dir / "sine.json").string(), "--frames", "0", "-o", out}),
                     "--frames: 0: must be");
  expect_input_error(run({"export", p, (dir / "sine.json").string(), "--frames", "-4", "-o", out}), "--frames");
  expect_input_error(run({"export", p, "--frames", "x", "-o", out}), "--frames");
  expect_input_error(run({"export", (dir / "gone.json").string(), "-o", out}), "leaf.glb");
  expect_input_error(run({"export", p, "-o", (dir / "s.obj").string()}), "expected .glb or .gltf");
  expect_input_error(run({"export", p, "-o", out, "--metres-per-pixel", "0"}), "--metres-per-pixel: 0: must be");
  expect_input_error(run({"export", p, "-o", out, "--fps", "-1"}), "--fps");
  expect_input_error(run({"export", p, (dir / "bad.json").string(), "-o", out}), "/export/metres_per_pixel = -1");
  expect_input_error(run({"export", p, (dir / "typo.json").string(), "-o", out}), "metres_per_pxel");
  expect_input_error(run({"export", (dir / "run.h5").string(), "-o", out}), "run.h5: no such file");
  expect_input_error(run({"export", p, "-o", out, "--points", (dir / "p.json" / "pts").string()}), "is not a folder");
  expect_input_error(run({"export", p}), "missing -o");
  EXPECT_EQ(test::count_files(dir.path()), 5);  // the inputs only: nothing half-written
}

}  // namespace
}  // namespace lp
