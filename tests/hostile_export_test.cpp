// Issue #18, point 9: exporting 20,000 instances x 1,000 frames took 2.7 GB (the keys held three
// times: the sampled track, the glTF buffer, tinygltf's GLB copy). export now samples the keys a
// chunk of frames at a time into a file beside the output and copies them into the scene as it
// writes it. Checked against the in-memory writer (sample_poses, build_gltf_scene,
// write_gltf_scene), which tests/export_test.cpp checks against the pose source itself.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <tiny_gltf.h>

#include "framework/export/gltf_export.h"
#include "framework/export/pose_sequence.h"
#include "framework/export/pose_track.h"
#include "framework/pattern/pattern_io.h"
#include "tests/support/gltf_reproject.h"
#include "tests/support/hostile.h"
#include "tests/support/random_pattern.h"

namespace lp {
namespace {

namespace fs = std::filesystem;

// The scene as the in-memory writer makes it, with the CLI's test_sine motion at 30 fps.
tinygltf::Model reference(const Pattern& p, long long frames) {
  const SceneFrame frame{p.width, p.height, 0.01};
  SineMotion motion(p, frames, 30.0);
  return build_gltf_scene(p, test::builtin_shapes(), sample_poses(p, &motion, frame, std::size_t{1} << 30), frame);
}

void expect_same_scene(const tinygltf::Model& got, const tinygltf::Model& want) {
  ASSERT_EQ(got.buffers.size(), want.buffers.size());
  for (std::size_t b = 0; b < want.buffers.size(); ++b) EXPECT_TRUE(got.buffers[b].data == want.buffers[b].data) << "buffer " << b;
  ASSERT_EQ(got.accessors.size(), want.accessors.size());
  for (std::size_t a = 0; a < want.accessors.size(); ++a) {
    EXPECT_EQ(got.accessors[a].bufferView, want.accessors[a].bufferView);
    EXPECT_EQ(got.accessors[a].byteOffset, want.accessors[a].byteOffset);
    EXPECT_EQ(got.accessors[a].count, want.accessors[a].count);
  }
  ASSERT_EQ(got.bufferViews.size(), want.bufferViews.size());
  for (std::size_t v = 0; v < want.bufferViews.size(); ++v) {
    EXPECT_EQ(got.bufferViews[v].byteOffset, want.bufferViews[v].byteOffset);
    EXPECT_EQ(got.bufferViews[v].byteLength, want.bufferViews[v].byteLength);
  }
  ASSERT_EQ(got.animations.size(), want.animations.size());
  EXPECT_EQ(got.nodes.size(), want.nodes.size());
  EXPECT_EQ(got.cameras.at(0).orthographic.zfar, want.cameras.at(0).orthographic.zfar);
}

TEST(HostileExport, StreamedKeysAreTheKeysInEveryContainer) {
  test::TempDir dir;
  // 3,000 instances: the CLI samples 64 MiB / (3,000 x 40 bytes) = 559 frames a chunk, so 1,200
  // frames take three chunks, the last one short.
  const Pattern p = test::random_pattern(320, 240, 3000, 4, 12, 21);
  save_pattern(dir / "p.json", p);
  test::write_text(dir / "sine.json", R"({"export": {"motion": "test_sine"}})");
  test::write_text(dir / "sine_bin.json", R"({"export": {"motion": "test_sine", "buffer": "external"}})");
  const tinygltf::Model want = reference(load_pattern(dir / "p.json"), 1200);
  for (const auto& [config, name] : {std::pair{"sine.json", "s.glb"}, {"sine.json", "s.gltf"}, {"sine_bin.json", "x.gltf"}}) {
    SCOPED_TRACE(name);
    const test::CliResult r = test::run_cli({"export", (dir / "p.json").string(), (dir / config).string(), "--frames", "1200",
                                             "-o", (dir / name).string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    expect_same_scene(test::read_gltf_model(dir / name), want);
  }
  EXPECT_TRUE(fs::exists(dir / "x.bin"));
  // Nothing else: no key file left behind.
  for (const auto& e : fs::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << e.path();
  // A static scene has no keys and the same bytes as before.
  ASSERT_EQ(test::run_cli({"export", (dir / "p.json").string(), "-o", (dir / "static.glb").string()}).exit_code, 0);
  const SceneFrame frame{p.width, p.height, 0.01};
  const Pattern loaded = load_pattern(dir / "p.json");
  expect_same_scene(test::read_gltf_model(dir / "static.glb"),
                    build_gltf_scene(loaded, test::builtin_shapes(), sample_poses(loaded, nullptr, frame, 1 << 30), frame));
}

TEST(HostileExport, TwentyThousandInstancesTimesAThousandFramesStayUnderOneGigabyte) {
  test::TempDir dir;
  save_pattern(dir / "p.json", test::random_pattern(1920, 1080, 20000, 3, 10, 3));
  test::write_text(dir / "a.json", "{}");
  const test::CliResult r =
      test::run_cli({"export", (dir / "p.json").string(), (dir / "a.json").string(), "--frames", "1000", "-o", (dir / "s.glb").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_LT(r.max_rss_kb, 1'000'000'000 / 1024) << "peak " << r.max_rss_kb << " KiB";
  EXPECT_GT(fs::file_size(dir / "s.glb"), 20000ull * 1000 * kKeyBytes);  // the keys are all there
  for (const auto& e : fs::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << e.path();
}

}  // namespace
}  // namespace lp
