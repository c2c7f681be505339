// Blender's Geometry Nodes route (issue 16, item 7): scripts/blender_points.py loads the exported
// point-cloud sequence into Blender (Debian's blender package, headless) and instances the shapes
// with Instance on Points; every instance Blender evaluates at a frame is compared with
// lightplan's own transform of that instance at that frame, and with the shape it should be.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "framework/export/pose_sequence.h"
#include "framework/export/scene_frame.h"
#include "framework/pattern/pattern_io.h"
#include "tests/support/blender_probe.h"
#include "tests/support/random_pattern.h"
#include "tests/support/test_support.h"

namespace lp {
namespace {

// Runs after the script: the evaluated instances of lightplan_points at each frame offset in
// LIGHTPLAN_PROBE_FRAMES, with the object each instances and its world matrix.
const char* kProbe = R"PY(
import bpy, json, os
scene = bpy.context.scene
obj = scene.objects["lightplan_points"]
out = {"frame_range": [scene.frame_start, scene.frame_end], "frames": {}}
for f in [int(x) for x in os.environ["LIGHTPLAN_PROBE_FRAMES"].split(",")]:
    scene.frame_set(scene.frame_start + f)
    dg = bpy.context.evaluated_depsgraph_get()
    out["frames"][str(f)] = [{"shape": i.object.original.name, "m": [list(r) for r in i.matrix_world]}
                             for i in dg.object_instances if i.is_instance and i.parent and i.parent.original == obj]
print("LIGHTPLAN_JSON " + json.dumps(out))
)PY";

TEST(ExportBlenderPoints, GeometryNodesInstanceEveryPointAsLightplanPlacesIt) {
  const std::string blender = test::find_on_path("blender");
  if (blender.empty())
    GTEST_SKIP() << "blender is not on PATH (scripts/install-deps.sh installs it): Geometry Nodes route not tested";

  test::TempDir dir;
  const Pattern base = test::random_pattern(320, 240, 14, 20, 60, 78);
  save_pattern(dir / "p.json", base);
  test::write_text(dir / "c.json", R"({"export": {"motion": "test_sine", "points_start_number": 1}})");
  const int frames = 10, fps = 24;
  const double m = 0.005;
  std::filesystem::create_directories(dir / "pts");
  const auto r = test::run_cli({"export", (dir / "p.json").string(), (dir / "c.json").string(), "--frames",
                                std::to_string(frames), "--fps", std::to_string(fps), "--metres-per-pixel", "0.005",
                                "-o", (dir / "scene.glb").string(), "--points", (dir / "pts" / "leaves").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  test::write_text(dir / "probe.py", kProbe);
  const std::vector<int> check_frames = {0, 4, 9};
  const auto b =
      test::run_program_env(blender,
                            {"--background", "--factory-startup", "--python-exit-code", "3", "--python",
                             (test::source_dir() / "scripts" / "blender_points.py").string(), "--python",
                             (dir / "probe.py").string(), "--", "--scene", (dir / "scene.glb").string(), "--points",
                             (dir / "pts" / "leaves").string(), "--save", (dir / "leaves.blend").string()},
                            {"LIGHTPLAN_PROBE_FRAMES=0,4,9"});
  ASSERT_EQ(b.exit_code, 0) << b.out << b.err;
  EXPECT_TRUE(std::filesystem::exists(dir / "leaves.blend"));
  const nlohmann::json j = test::probe_json(b);
  ASSERT_FALSE(j.is_null());
  EXPECT_EQ(j["frame_range"][1].get<int>() - j["frame_range"][0].get<int>() + 1, frames);

  const SceneFrame frame{base.width, base.height, m};
  SineMotion motion(base, frames, fps);
  Pattern pose;
  int compared = 0;
  for (int k = 0; k < frames; ++k) {
    motion.pose(k, pose);
    if (std::find(check_frames.begin(), check_frames.end(), k) == check_frames.end()) continue;
    const auto& got = j["frames"][std::to_string(k)];
    ASSERT_EQ(got.size(), base.instances.size()) << "frame " << k;
    for (std::size_t i = 0; i < base.instances.size(); ++i) {
      const Eigen::Matrix4d want = test::blender_world_matrix(node_trs(pose.instances[i], frame));
      // The instance at this place (instances are found by where they are, not by order).
      double best = 1e300;
      const nlohmann::json* match = nullptr;
      for (const auto& g : got) {
        const double d = std::hypot(g["m"][0][3].get<double>() - want(0, 3), g["m"][1][3].get<double>() - want(1, 3),
                                    g["m"][2][3].get<double>() - want(2, 3));
        if (d < best) best = d, match = &g;
      }
      ASSERT_NE(match, nullptr);
      char shape[32];
      std::snprintf(shape, sizeof shape, "lightplan_shape_%04d", base.instances[i].shape);
      EXPECT_EQ((*match)["shape"], shape) << "instance " << i << " frame " << k;
      for (int row = 0; row < 4; ++row)
        for (int col = 0; col < 4; ++col)
          EXPECT_NEAR((*match)["m"][row][col].get<double>(), want(row, col), 1e-4)
              << "instance " << i << " frame " << k;
      ++compared;
    }
  }
  EXPECT_EQ(compared, 3 * static_cast<int>(base.instances.size()));
}

TEST(ExportBlenderPoints, MissingSequenceIsOneClearLine) {
  const std::string blender = test::find_on_path("blender");
  if (blender.empty()) GTEST_SKIP() << "blender is not on PATH";
  test::TempDir dir;
  const auto b =
      test::run_program(blender, {"--background", "--factory-startup", "--python-exit-code", "3", "--python",
                                  (test::source_dir() / "scripts" / "blender_points.py").string(), "--", "--scene",
                                  (dir / "none.glb").string(), "--points", (dir / "none").string()});
  EXPECT_NE(b.exit_code, 0);
  EXPECT_THAT(b.out + b.err, ::testing::HasSubstr("blender_points.py: --points: no "));
}

}  // namespace
}  // namespace lp
