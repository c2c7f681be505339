// Reading the final pattern back from an optimizer run file, as export (and animate) take it.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "framework/core/error.h"
#include "framework/track/hdf5_recorder.h"
#include "framework/track/run_pattern.h"
#include "framework/pattern/pattern_io.h"
#include "tests/support/gltf_reproject.h"
#include "tests/support/random_pattern.h"
#include "tests/support/test_support.h"

namespace lp {
namespace {

using ::testing::HasSubstr;

RunMetadata meta_for(const Pattern& p) {
  RunMetadata meta;
  meta.run_id = "test";
  meta.strategy = "test";
  meta.config_json = "{}";
  meta.candidates = 2;
  meta.width = p.width;
  meta.height = p.height;
  meta.shapes = p.shapes;
  return meta;
}

std::string error_of(const std::filesystem::path& path) {
  try {
    load_run_pattern(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(RunPattern, ReadsTheFinalPatternTheRecorderWrote) {
  test::TempDir dir;
  const Pattern p = test::random_pattern(120, 90, 17, 5, 30, 4);
  {
    Hdf5Recorder rec(dir / "run.h5", meta_for(p), TrackOptions{});
    RunSummary s;
    s.reason = StopReason::IterationLimit;
    rec.end(s, p);
  }
  const Pattern q = load_run_pattern(dir / "run.h5");
  EXPECT_EQ(q.width, 120);
  EXPECT_EQ(q.height, 90);
  EXPECT_EQ(q.shapes, p.shapes);
  ASSERT_EQ(q.instances.size(), p.instances.size());
  for (std::size_t i = 0; i < q.instances.size(); ++i) {
    EXPECT_EQ(q.instances[i].x, p.instances[i].x);
    EXPECT_EQ(q.instances[i].scale, p.instances[i].scale);
    EXPECT_EQ(q.instances[i].rotation, p.instances[i].rotation);
    EXPECT_EQ(q.instances[i].shape, p.instances[i].shape);
    EXPECT_EQ(q.instances[i].color, p.instances[i].color);
  }
}

TEST(RunPattern, RefusesUnfinishedRunsAndOtherFiles) {
  test::TempDir dir;
  const Pattern p = test::random_pattern(50, 50, 3, 5, 10, 1);
  { Hdf5Recorder rec(dir / "failed.h5", meta_for(p), TrackOptions{}); }  // never ended: status "failed"
  EXPECT_THAT(error_of(dir / "failed.h5"), HasSubstr("/pattern/final: is empty: the run's status is 'failed'"));
  test::write_text(dir / "text.h5", "not hdf5");
  EXPECT_THAT(error_of(dir / "text.h5"), HasSubstr("is not an HDF5 file"));
  EXPECT_THAT(error_of(dir / "none.h5"), HasSubstr("none.h5: no such file"));
}

TEST(RunPattern, ExportFromARunFileEqualsExportFromItsPattern) {
  test::TempDir dir;
  const Pattern p = test::random_pattern(160, 120, 9, 5, 30, 6);
  {
    Hdf5Recorder rec(dir / "run.h5", meta_for(p), TrackOptions{});
    rec.end(RunSummary{}, p);
  }
  save_pattern(dir / "p.json", p);
  for (const char* in : {"run.h5", "p.json"}) {
    const auto r = test::run_cli({"export", (dir / in).string(), "-o", (dir / (std::string(in) + ".glb")).string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  const tinygltf::Model a = test::read_gltf_model(dir / "run.h5.glb"), b = test::read_gltf_model(dir / "p.json.glb");
  ASSERT_EQ(a.nodes.size(), b.nodes.size());
  for (std::size_t i = 0; i < a.nodes.size(); ++i) {
    EXPECT_EQ(a.nodes[i].translation, b.nodes[i].translation);
    EXPECT_EQ(a.nodes[i].rotation, b.nodes[i].rotation);
    EXPECT_EQ(a.nodes[i].scale, b.nodes[i].scale);
  }
  EXPECT_EQ(a.materials.size(), b.materials.size());
}

}  // namespace
}  // namespace lp
