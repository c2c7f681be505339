// A real client reads the export: Blender (Debian's blender package, installed by
// scripts/install-deps.sh) imports the animated .glb headless, and what it built is compared
// with lightplan's own transforms. One Blender run: it takes seconds to start.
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

// Imports argv[0] at argv[1] fps and prints one JSON line: object counts, cameras, the actions'
// frame range, and the world matrices of the named objects at the given frames.
// import_shading="FLAT": Debian 12's Blender 3.4.1 importer calls np.bool for the default
// ("NORMALS"), which NumPy 1.24 removed; flat is right for flat light shapes anyway.
const char* kProbe = R"PY(
import bpy, json, sys
argv = sys.argv[sys.argv.index("--") + 1:]
path, fps, names, frames = argv[0], int(argv[1]), argv[2].split(","), [int(f) for f in argv[3].split(",")]
bpy.ops.wm.read_factory_settings(use_empty=True)
scene = bpy.context.scene
scene.render.fps, scene.render.fps_base = fps, 1.0
bpy.ops.import_scene.gltf(filepath=path, import_shading="FLAT")
objs = scene.objects
out = {"mesh_objects": sum(1 for o in objs if o.type == "MESH"),
       "cameras": [{"type": o.data.type, "ortho_scale": o.data.ortho_scale} for o in objs if o.type == "CAMERA"]}
ranges = [a.frame_range for a in bpy.data.actions]
out["action_range"] = [min(r[0] for r in ranges), max(r[1] for r in ranges)] if ranges else None
# The importer keys actions, not the scene range: set it from them, as an artist would.
if ranges:
    scene.frame_start, scene.frame_end = int(out["action_range"][0]), int(out["action_range"][1])
out["scene_range"] = [scene.frame_start, scene.frame_end]
out["matrices"] = {}
for f in frames:
    scene.frame_set(f)
    for n in names:
        out["matrices"].setdefault(n, {})[str(f)] = [list(r) for r in objs[n].matrix_world]
print("LIGHTPLAN_JSON " + json.dumps(out))
)PY";

TEST(ExportBlender, ImportedSceneMatchesLightplansTransforms) {
  const std::string blender = test::find_on_path("blender");
  if (blender.empty())
    GTEST_SKIP() << "blender is not on PATH (scripts/install-deps.sh installs it): Blender import not tested";

  test::TempDir dir;
  const Pattern base = test::random_pattern(320, 240, 12, 20, 60, 77);
  save_pattern(dir / "p.json", base);
  test::write_text(dir / "c.json", R"({"export": {"motion": "test_sine"}})");
  const int frames = 24, fps = 24;
  const double m = 0.005;
  const auto r =
      test::run_cli({"export", (dir / "p.json").string(), (dir / "c.json").string(), "--frames", std::to_string(frames),
                     "--fps", std::to_string(fps), "--metres-per-pixel", "0.005", "-o", (dir / "scene.glb").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  test::write_text(dir / "probe.py", kProbe);

  const std::vector<int> check_nodes = {0, 5, 11}, check_frames = {0, 7, 23};
  std::string names, frame_list;
  for (int i : check_nodes) {
    char n[32];
    std::snprintf(n, sizeof n, "instance_%05d", i);
    if (!names.empty()) names += ',';
    names += n;
  }
  for (int k : check_frames) {
    if (!frame_list.empty()) frame_list += ',';
    frame_list += std::to_string(k);
  }
  const auto b = test::run_program(
      blender, {"--background", "--factory-startup", "--python-exit-code", "3", "--python", (dir / "probe.py").string(),
                "--", (dir / "scene.glb").string(), std::to_string(fps), names, frame_list});
  ASSERT_EQ(b.exit_code, 0) << b.out << b.err;
  const nlohmann::json j = test::probe_json(b);
  ASSERT_FALSE(j.is_null());

  EXPECT_EQ(j["mesh_objects"].get<int>(), 12);
  ASSERT_EQ(j["cameras"].size(), 1u);
  EXPECT_EQ(j["cameras"][0]["type"], "ORTHO");
  EXPECT_NEAR(j["cameras"][0]["ortho_scale"].get<double>(), 320 * m, 1e-6);  // 2 max(xmag, ymag)
  ASSERT_TRUE(j["action_range"].is_array());
  EXPECT_EQ(j["action_range"][1].get<double>() - j["action_range"][0].get<double>() + 1, frames);
  EXPECT_EQ(j["scene_range"][1].get<int>() - j["scene_range"][0].get<int>() + 1, frames);

  const SceneFrame frame{base.width, base.height, m};
  SineMotion motion(base, frames, fps);
  Pattern pose;
  int compared = 0;
  for (int k = 0; k < frames; ++k) {
    motion.pose(k, pose);
    if (std::find(check_frames.begin(), check_frames.end(), k) == check_frames.end()) continue;
    for (int i : check_nodes) {
      char n[32];
      std::snprintf(n, sizeof n, "instance_%05d", i);
      const auto& got = j["matrices"][n][std::to_string(k)];
      const Eigen::Matrix4d want = test::blender_world_matrix(node_trs(pose.instances[i], frame));
      for (int row = 0; row < 4; ++row)
        for (int col = 0; col < 4; ++col)
          EXPECT_NEAR(got[row][col].get<double>(), want(row, col), 1e-4)
              << n << " frame " << k << " (" << row << "," << col << ")";
      ++compared;
    }
  }
  EXPECT_EQ(compared, 9);
}

}  // namespace
}  // namespace lp
