// Issue #29, items 13 and 14: the studio never writes over what it was not asked to. Saving a
// config replaced any existing .json, a run's pattern file included, even with "overwrite":
// false; a job writing runs/y.h5 and one writing runs/y.preview.h5 both wrote runs/y.preview.png
// (A's live preview over B's final render). Save follows upload's rule, and a job whose outputs,
// derived names included, meet a running job's is refused at its start.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "app/studio/studio.h"
#include "support/studio_workspace.h"
#include "support/test_support.h"

namespace lp {
namespace {

namespace fs = std::filesystem;
using studio::ApiRequest;
using studio::ApiResponse;

studio::StudioOptions four_running() {
  studio::StudioOptions o;
  o.max_running = 4;
  return o;
}

struct Workspace : test::StudioWorkspace {
  Workspace() : StudioWorkspace(four_running()) {}
  // A run that goes on until stopped, paused at once so it writes nothing meanwhile.
  ApiResponse start(const std::string& output) {
    const Json config = {{"guide", "guides/strokes.png"},
                         {"size", {64, 48}},
                         {"threads", 1},
                         {"stop", {{"max_seconds", 0}, {"max_iterations", 0}, {"converge", false}}}};
    const ApiResponse r = post("/api/optimize", {{"config", config}, {"output", output}});
    if (r.status == 201) post("/api/jobs/" + Json::parse(r.body)["id"].get<std::string>() + "/pause", Json::object());
    return r;
  }
  void stop_all() { studio->stop_all(); }
};

std::string error_of(const ApiResponse& r) { return Json::parse(r.body).value("error", ""); }

TEST(StudioClobber, SavingAConfigKeepsAnExistingFileUnlessAskedToReplaceIt) {
  Workspace w;
  const Json config = {{"guide", "guides/strokes.png"}};
  ASSERT_EQ(w.post("/api/config/save", {{"path", "configs/a.json"}, {"config", config}}).status, 201);
  const std::string before = test::read_text(w.ws / "configs/a.json");
  const Json other = {{"guide", "guides/other.png"}};
  for (const Json& overwrite : {Json(false), Json()}) {
    Json body = {{"path", "configs/a.json"}, {"config", other}};
    if (!overwrite.is_null()) body["overwrite"] = overwrite;
    const ApiResponse r = w.post("/api/config/save", body);
    EXPECT_EQ(r.status, 409) << r.body;
    EXPECT_EQ(error_of(r), "configs/a.json: already exists (save with \"overwrite\": true to replace it)");
  }
  EXPECT_EQ(test::read_text(w.ws / "configs/a.json"), before);
  const ApiResponse r =
      w.post("/api/config/save", {{"path", "configs/a.json"}, {"config", other}, {"overwrite", true}});
  EXPECT_EQ(r.status, 201) << r.body;
  EXPECT_NE(test::read_text(w.ws / "configs/a.json").find("other.png"), std::string::npos);
  EXPECT_EQ(w.post("/api/config/save", {{"path", "configs/b.json"}, {"config", other}, {"overwrite", "yes"}}).status,
            400);
}

TEST(StudioClobber, SavingAConfigNeverWritesARunsPatternFile) {
  Workspace w;
  fs::create_directories(w.ws / "runs");
  test::write_text(w.ws / "runs/x.pattern.json", "{\"pattern\": 1}\n");
  for (const std::string name : {"runs/x.pattern.json", "runs/new.pattern.json", "runs/x.layer.pattern.json"}) {
    const ApiResponse r = w.post("/api/config/save", {{"path", name}, {"config", Json::object()}, {"overwrite", true}});
    EXPECT_EQ(r.status, 409) << name << ": " << r.body;
    EXPECT_NE(error_of(r).find("a run's pattern file"), std::string::npos) << r.body;
  }
  EXPECT_EQ(test::read_text(w.ws / "runs/x.pattern.json"), "{\"pattern\": 1}\n");
  EXPECT_FALSE(fs::exists(w.ws / "runs/new.pattern.json"));
}

TEST(StudioClobber, AJobWhoseDerivedNamesMeetARunningJobsIsRefusedAtStart) {
  Workspace w;
  // runs/y.h5 writes runs/y.preview.png live; runs/y.preview.h5 writes it as its final render.
  for (const auto& [first, second] :
       {std::pair<std::string, std::string>{"runs/y.h5", "runs/y.preview.h5"}, {"runs/z.preview.h5", "runs/z.h5"}}) {
    SCOPED_TRACE(first + " then " + second);
    ASSERT_EQ(w.start(first).status, 201);
    const ApiResponse r = w.start(second);
    EXPECT_EQ(r.status, 409) << r.body;
    const std::string shared = first.substr(0, 6) + ".preview.png";
    EXPECT_EQ(error_of(r).rfind(shared + ": a running job writes it", 0), 0u) << error_of(r);
    EXPECT_FALSE(fs::exists(w.ws / second)) << "the refused job began writing";
    w.stop_all();
  }
  // Distinct names are fine together.
  EXPECT_EQ(w.start("runs/p.h5").status, 201);
  EXPECT_EQ(w.start("runs/q.h5").status, 201);
  w.stop_all();
}

}  // namespace
}  // namespace lp
