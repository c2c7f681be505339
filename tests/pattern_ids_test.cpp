// Instance identities and stored motion groups (issue 25, item 1) through every place a pattern
// goes: the change set, the pattern file, the run file (final pattern and snapshots), and the
// errors a bad file gets.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "framework/core/error.h"
#include "framework/objective/change_set.h"
#include "framework/pattern/pattern_io.h"
#include "framework/track/hdf5_recorder.h"
#include "framework/track/hdf5_util.h"
#include "framework/track/run_pattern.h"
#include "framework/track/run_snapshots.h"
#include "tests/support/gltf_reproject.h"
#include "tests/support/random_pattern.h"
#include "tests/support/test_support.h"

namespace lp {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

Pattern with_ids(int count, std::uint64_t seed) {
  Pattern p = test::random_pattern(120, 90, count, 5, 20, seed);
  p.has_ids = true;
  for (std::size_t i = 0; i < p.instances.size(); ++i) p.instances[i].id = 100 + 7 * i;
  p.groups.fuzzifier = 1.5;
  p.groups.centres = {{10.25, 20.5}, {100.0 / 3.0, 80}};
  return p;
}

std::vector<std::uint64_t> ids_of(const Pattern& p) {
  std::vector<std::uint64_t> v;
  for (const Instance& in : p.instances) v.push_back(in.id);
  return v;
}

TEST(PatternIds, ReplacementsKeepTheirIdAdditionsGetFreshOnesRemovalsRenumberNobody) {
  const Pattern ref = with_ids(5, 1);  // ids 100 107 114 121 128
  ChangeSet c;
  Instance moved = ref.instances[1];
  moved.x += 3;
  moved.id = 9;  // ignored: a replacement is the same instance
  c.replaced = {{1, moved}};
  c.removed = {4};  // the largest id: the next fresh one is still above it
  c.added = {ref.instances[0], ref.instances[0]};
  Pattern out;
  apply_change(ref, c, out);
  EXPECT_EQ(ids_of(out), (std::vector<std::uint64_t>{100, 107, 114, 121, 129, 130}));
  EXPECT_EQ(out.groups, ref.groups);
  Pattern in_place = ref;
  apply_change(in_place, c);
  EXPECT_EQ(ids_of(in_place), ids_of(out));
  // Without identities nothing is numbered (the index stands in).
  Pattern plain = test::random_pattern(120, 90, 5, 5, 20, 1);
  apply_change(plain, c);
  EXPECT_EQ(ids_of(plain), (std::vector<std::uint64_t>(6, 0)));
}

TEST(PatternIds, SurviveSaveAndLoadOfThePatternFile) {
  test::TempDir dir;
  const Pattern p = with_ids(9, 2);
  save_pattern(dir / "p.json", p);
  const Json doc = parse_json_file(dir / "p.json");
  EXPECT_EQ(doc["version"], 2);
  EXPECT_EQ(doc["instances"][3]["id"], 121);
  const Pattern q = load_pattern(dir / "p.json");
  EXPECT_TRUE(q.has_ids);
  EXPECT_EQ(q.instances, p.instances);
  EXPECT_EQ(q.groups, p.groups);  // bit for bit: 100/3 too
  // A pattern without identities is still written as version 1, for earlier readers.
  save_pattern(dir / "old.json", test::random_pattern(120, 90, 4, 5, 20, 2));
  const Json old = parse_json_file(dir / "old.json");
  EXPECT_EQ(old["version"], 1);
  EXPECT_FALSE(old["instances"][0].contains("id"));
  EXPECT_FALSE(load_pattern(dir / "old.json").has_ids);
}

std::string error_of(const std::string& text) {
  try {
    pattern_from_json(parse_json_text(text, "p.json"), "p.json", fs::current_path());
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

std::string doc(const std::string& instances, const std::string& extra = "", int version = 2) {
  return R"({"version": )" + std::to_string(version) +
         R"(, "width": 8, "height": 8, "shapes": ["builtin:square"], "instances": [)" + instances + "]" + extra + "}";
}

TEST(PatternIds, BadIdsAndGroupsAreOneLineNamingTheField) {
  const std::string a = R"({"x": 1, "y": 1, "scale": 2, "id": 4})", b = R"({"x": 2, "y": 2, "scale": 2, "id": 4})";
  EXPECT_THAT(error_of(doc(a + "," + b)), HasSubstr("p.json: /instances/1/id = 4: duplicate of /instances/0/id"));
  EXPECT_THAT(error_of(doc(R"({"x": 1, "y": 1, "scale": 2, "id": -3})")),
              HasSubstr("/instances/0/id = -3: must be an integer"));
  EXPECT_THAT(error_of(doc(R"({"x": 1, "y": 1, "scale": 2, "id": 2.5})")),
              HasSubstr("/instances/0/id = 2.5: must be an integer"));
  EXPECT_THAT(error_of(doc(R"({"x": 1, "y": 1, "scale": 2, "id": "7"})")), HasSubstr("/instances/0/id = \"7\""));
  EXPECT_THAT(error_of(doc(R"({"x": 1, "y": 1, "scale": 2, "id": 9007199254740992})")), HasSubstr("/instances/0/id"));
  EXPECT_THAT(error_of(doc(a + R"(, {"x": 2, "y": 2, "scale": 2})")), HasSubstr("/instances/1/id: missing"));
  EXPECT_THAT(error_of(doc(a, "", 1)), HasSubstr("/instances/0/id = 4: is a version-2 field"));
  const std::string plain = R"({"x": 1, "y": 1, "scale": 2})";
  EXPECT_THAT(error_of(doc(plain, R"(, "groups": {"fuzzifier": 2, "centres": [[1, 2]]})")),
              HasSubstr(": needs an \"id\" on every instance"));
  const std::vector<std::pair<std::string, std::string>> groups = {
      {R"("groups": [1, 2])", "/groups = [1,2]"},
      {R"("groups": {"centres": [[1, 2]]})", "/groups/fuzzifier"},
      {R"("groups": {"fuzzifier": 1, "centres": [[1, 2]]})", "/groups/fuzzifier = 1"},
      {R"("groups": {"fuzzifier": 2})", "/groups/centres: required"},
      {R"("groups": {"fuzzifier": 2, "centres": []})", "/groups/centres"},
      {R"("groups": {"fuzzifier": 2, "centres": [[1, 2], [3]]})", "/groups/centres/1 = [3]"},
      {R"("groups": {"fuzzifier": 2, "centres": [[1, "a"]]})", "/groups/centres/0/1"},
      {R"("groups": {"fuzzifier": 2, "centres": [[1, 2e7]]})", "/groups/centres/0/1 = 2e+07"},
      {R"("groups": {"fuzzifier": 2, "centres": [[1, 2]], "seed": 3})", "/groups/seed"},
  };
  for (const auto& [g, what] : groups) {
    const std::string e = error_of(doc(a, ", " + g));
    EXPECT_THAT(e, StartsWith("p.json: ")) << g;
    EXPECT_THAT(e, HasSubstr(what)) << g;
    EXPECT_EQ(e.find('\n'), std::string::npos) << e;
  }
}

RunMetadata meta_for(const Pattern& p) {
  RunMetadata meta;
  meta.run_id = meta.strategy = "test";
  meta.config_json = "{}";
  meta.candidates = 2;
  meta.width = p.width;
  meta.height = p.height;
  meta.shapes = p.shapes;
  meta.has_ids = p.has_ids;
  meta.groups = p.groups;
  return meta;
}

void record(const fs::path& path, const Pattern& p) {
  TrackOptions track;
  track.pattern_every = 1;
  Hdf5Recorder rec(path, meta_for(p), track);
  IterationRecord r;
  r.accepted = true;
  r.instances = static_cast<std::int32_t>(p.instances.size());
  rec.on_iteration(r, p);
  RunSummary s;
  s.reason = StopReason::IterationLimit;
  rec.end(s, p);
}

TEST(PatternIds, SurviveTheRunFilesFinalPatternAndSnapshots) {
  test::TempDir dir;
  const Pattern p = with_ids(11, 3);
  record(dir / "run.h5", p);
  const Pattern q = load_run_pattern(dir / "run.h5");
  EXPECT_TRUE(q.has_ids);
  EXPECT_EQ(q.instances, p.instances);
  EXPECT_EQ(q.groups, p.groups);
  RunSnapshots snaps(dir / "run.h5", "");
  ASSERT_EQ(snaps.snapshots(), 1u);
  const Pattern s = snaps.read(0, 0);
  EXPECT_EQ(s.instances, p.instances);
  EXPECT_EQ(s.groups, p.groups);
  // A run of a pattern without ids stores no id column and reads back without them.
  Pattern plain = test::random_pattern(120, 90, 4, 5, 20, 2);
  record(dir / "plain.h5", plain);
  const Pattern r = load_run_pattern(dir / "plain.h5");
  EXPECT_FALSE(r.has_ids);
  EXPECT_TRUE(r.groups.empty());
  EXPECT_EQ(r.instances, plain.instances);
}

TEST(PatternIds, DuplicateIdsInARunFileNameTheFileAndTheRow) {
  test::TempDir dir;
  Pattern p = with_ids(4, 3);
  p.instances[3].id = p.instances[1].id;
  record(dir / "run.h5", p);
  try {
    load_run_pattern(dir / "run.h5");
    FAIL() << "read";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("run.h5: /pattern/final: /instances/3/id = 107: duplicate of /instances/1/id"));
  }
}

TEST(PatternIds, MalformedStoredGroupsInARunFileNameTheAttributeAndTheField) {
  test::TempDir dir;
  for (const auto& [groups, what] : std::vector<std::pair<std::string, std::string>>{
           {R"({"fuzzifier": 1, "centres": [[1, 2]]})", "/fuzzifier = 1: must be in (1, 10]"},
           {R"({"fuzzifier": 2, "centres": [[1, 2, 3]]})", "/centres/0 = [1,2,3]"},
           {R"([1])", " = [1]: must be"}}) {
    const fs::path run = dir / "run.h5";
    fs::remove(run);
    record(run, with_ids(3, 3));
    {
      h5::Handle f(H5Fopen(run.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
      h5::Handle pg(H5Gopen2(f, "pattern", H5P_DEFAULT), H5Gclose);
      h5::set_string_attribute(pg, "groups", groups);
    }
    try {
      load_run_pattern(run);
      ADD_FAILURE() << groups << " was read";
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr("run.h5: /pattern attribute groups: " + what)) << groups;
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
    }
  }
  // Groups without ids in the rows are refused too.
  fs::remove(dir / "run.h5");
  Pattern plain = test::random_pattern(120, 90, 3, 5, 20, 2);
  record(dir / "run.h5", plain);
  {
    h5::Handle f(H5Fopen((dir / "run.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose);
    h5::Handle pg(H5Gopen2(f, "pattern", H5P_DEFAULT), H5Gclose);
    h5::set_string_attribute(pg, "groups", R"({"fuzzifier": 2, "centres": [[1, 2]]})");
  }
  EXPECT_THROW(load_run_pattern(dir / "run.h5"), InputError);
}

TEST(PatternIds, BadPatternFilesAreExitCodeTwoWithOneLine) {
  test::TempDir dir;
  test::write_text(dir / "p.json",
                   doc(R"({"x": 1, "y": 1, "scale": 2, "id": 1}, {"x": 2, "y": 2, "scale": 2, "id": 1})"));
  test::write_text(dir / "g.json", doc(R"({"x": 1, "y": 1, "scale": 2, "id": 1})",
                                       R"(, "groups": {"fuzzifier": 2, "centres": [[1]]})"));
  for (const auto& [file, what] : std::vector<std::pair<std::string, std::string>>{
           {"p.json", "/instances/1/id = 1: duplicate"}, {"g.json", "/groups/centres/0 = [1]"}}) {
    const fs::path out = dir / ("frames-" + file);
    const test::CliResult r = test::run_cli({"animate", (dir / file).string(), "--frames", "2", "-o", out.string()});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_THAT(r.err, HasSubstr(file + ": " + what));
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(out));
  }
}

TEST(PatternIds, OptimizeStoresIdsAndGroupsTheSameAtOneTwoAndEightThreadsAndAnimateMovesThem) {
  test::TempDir dir;
  std::string pgm = "P5 64 48 255\n";
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 64; ++x) pgm += static_cast<char>((x > 8 && x < 22) || (y > 30 && y < 38) ? 255 : 0);
  test::write_text(dir / "guide.pgm", pgm);
  std::vector<std::string> texts;
  for (int threads : {1, 2, 8}) {
    const fs::path config = dir / ("c" + std::to_string(threads) + ".json");
    test::write_text(config, R"({"seed": 5, "threads": )" + std::to_string(threads) +
                                 R"(, "guide": "guide.pgm", "size": [64, 48], "strategy": {"type": "local_search"},
        "stop": {"max_iterations": 300, "max_seconds": 0}, "track": {"preview": false}, "animation": {"groups": 3}})");
    const fs::path run = dir / ("run" + std::to_string(threads) + ".h5");
    const test::CliResult r = test::run_cli({"optimize", config.string(), "-o", run.string(), "--quiet"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    texts.push_back(test::read_text(dir / ("run" + std::to_string(threads) + ".pattern.json")));
    const Pattern file = load_pattern(dir / ("run" + std::to_string(threads) + ".pattern.json"));
    const Pattern final = load_run_pattern(run);
    EXPECT_TRUE(has_identity_motion(file));
    EXPECT_EQ(file.groups.centres.size(), 3u);
    EXPECT_EQ(final.instances, file.instances);
    EXPECT_EQ(final.groups, file.groups);
  }
  EXPECT_EQ(texts[1], texts[0]);
  EXPECT_EQ(texts[2], texts[0]);
  const test::CliResult a =
      test::run_cli({"animate", (dir / "run1.h5").string(), "--frames", "3", "-o", (dir / "frames").string()});
  EXPECT_EQ(a.exit_code, 0) << a.err;
}

TEST(PatternIds, TheGltfExportCarriesEachInstancesIdInItsNodesExtras) {
  test::TempDir dir;
  Pattern p = with_ids(3, 6);
  p.instances[2].id = kMaxInstanceId;  // exact in the extras' double
  save_pattern(dir / "p.json", p);
  const auto r = test::run_cli({"export", (dir / "p.json").string(), "-o", (dir / "s.glb").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const tinygltf::Model m = test::read_gltf_model(dir / "s.glb");
  ASSERT_GE(m.nodes.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    ASSERT_TRUE(m.nodes[i].extras.Has("lightplan_id")) << i;
    EXPECT_EQ(m.nodes[i].extras.Get("lightplan_id").GetNumberAsDouble(), static_cast<double>(p.instances[i].id));
  }
  save_pattern(dir / "old.json", test::random_pattern(120, 90, 2, 5, 20, 6));
  ASSERT_EQ(test::run_cli({"export", (dir / "old.json").string(), "-o", (dir / "o.glb").string()}).exit_code, 0);
  EXPECT_FALSE(test::read_gltf_model(dir / "o.glb").nodes[0].extras.Has("lightplan_id"));
}

}  // namespace
}  // namespace lp
