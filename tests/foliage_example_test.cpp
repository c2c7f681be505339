// The bundled foliage example: the maple-leaf asset is a valid flat five-lobed leaf, and
// experiments/foliage.json animates into soft light masks.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "framework/image/guide.h"
#include "framework/pattern/pattern_io.h"
#include "framework/shape/gltf_loader.h"
#include "tests/support/test_support.h"
#include "tests/support/sanitizers.h"

namespace lp {
namespace {

namespace fs = std::filesystem;

TEST(FoliageExample, MapleLeafIsAFlatFanWithFiveLobes) {
  const GltfMesh g = load_gltf(test::source_dir() / "experiments/assets/maple_leaf.gltf");
  EXPECT_TRUE(g.warnings.empty());
  const Mesh& m = g.mesh;
  ASSERT_GT(m.triangles.size(), 100u);
  for (const auto& p : m.positions) EXPECT_EQ(p.z(), 0.0);
  // Every fan triangle turns the same way: the centre sees the whole outline, so the fan
  // covers the leaf exactly once.
  for (const auto& t : m.triangles) {
    const Eigen::Vector3d u = m.positions[t[1]] - m.positions[t[0]], v = m.positions[t[2]] - m.positions[t[0]];
    EXPECT_GT(u.x() * v.y() - u.y() * v.x(), 0.0);
  }
  // Lobes: runs of the outline away from the centre, the stem (thin, straight down) excluded.
  // The threshold sits low on the lobes, where the teeth cannot split a run in two.
  int lobes = 0;
  bool out = false;
  for (std::size_t i = 1; i < m.positions.size(); ++i) {
    const auto& p = m.positions[i];
    const bool far = std::hypot(p.x(), p.y()) > 0.36 && !(std::abs(p.x()) < 0.05 && p.y() < 0);
    if (far && !out) ++lobes;
    out = far;
  }
  EXPECT_EQ(lobes, 5);
}

TEST(FoliageExample, ConfigAnimatesIntoSoftLightMasks) {
  test::TempDir dir;
  Pattern p;
  p.width = 128;
  p.height = 96;
  p.shapes = {(test::source_dir() / "experiments/assets/maple_leaf.gltf").string(), "builtin:leaf"};
  for (int k = 0; k < 6; ++k) {
    Instance in;
    in.x = 20 + 18 * k;
    in.y = 48;
    in.scale = 30;
    in.shape = k % 2;
    p.instances.push_back(in);
  }
  save_pattern(dir / "p.json", p);
  const auto r =
      test::run_cli({"animate", (dir / "p.json").string(), (test::source_dir() / "experiments/foliage.json").string(),
                     "--frames", "3", "-o", (dir / "out").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Image f = load_guide_native(dir / "out" / "frame.0003.png");
  int grey = 0;
  for (float v : f.data) grey += v > 0.05f && v < 0.95f;
  EXPECT_GT(grey, 100);                                   // penumbrae
  EXPECT_GT(f.at(2, 2), 0.95f);                           // light away from the leaves
  EXPECT_TRUE(fs::exists(dir / "out" / "animation.h5"));  // z against the example's guide
}

TEST(FoliageExample, LayeredSceneOptimizesAndAnimatesBothLayers) {
  LIGHTPLAN_SCALE_TEST_NOT_UNDER_SANITIZERS("the whole layered example; LayersCli covers its paths");
  test::TempDir dir;
  const std::string config = (test::source_dir() / "experiments/foliage_layers.json").string();
  const auto o = test::run_cli({"optimize", config, "--quiet", "--size", "128x96", "--max-iterations", "15",
                                "--max-seconds", "0", "-o", (dir / "run.h5").string()});
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_TRUE(fs::exists(dir / "run.canopy.pattern.json"));
  EXPECT_TRUE(fs::exists(dir / "run.branch.pattern.json"));
  const auto a =
      test::run_cli({"animate", (dir / "run.h5").string(), config, "--frames", "2", "-o", (dir / "out").string()});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_NE(a.out.find("in 2 layers"), std::string::npos) << a.out;
  const Image f = load_guide_native(dir / "out" / "frame.0002.png");
  int grey = 0;
  for (float v : f.data) grey += v > 0.05f && v < 0.95f;
  EXPECT_GT(grey, 100);  // penumbrae of both layers' blur
}

}  // namespace
}  // namespace lp
