// The studio's API given issue 25's and 26's bad inputs (in_motion's T, density's sigma, the
// convergence rule, a memory budget too small for T states): the reader's one line with its
// pointer, a 400, and nothing in the workspace, not even the output's folder, which the studio
// made before the objective refused.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "app/jobs/optimize_job.h"
#include "support/hostile.h"
#include "support/job_sinks.h"
#include "support/studio_workspace.h"
#include "support/test_support.h"

namespace lp {
namespace {

using studio::ApiRequest;
using studio::ApiResponse;

using RefusalStudio = test::StudioWorkspace;

// A 32x24 render of the bundled strokes, two iterations, with `extra` merged in.
Json refusal_config(const Json& extra) {
  Json c = {{"guide", "guides/strokes.png"},
            {"size", {32, 24}},
            {"stop", {{"max_iterations", 2}, {"max_seconds", 0}}},
            {"track", {{"preview", false}}}};
  c.merge_patch(extra);
  return c;
}

const Json kInMotionTooLong = {{"objective", {{"type", "in_motion"}, {"frames", 20}, {"loop", 10}}}};
const Json kSigmaTooWide = {{"objective", {{"type", "density"}, {"sigma", 30}}}};

void expect_refused_with(const ApiResponse& r, const std::string& line) {
  EXPECT_EQ(r.status, 400) << r.body;
  const std::string error = Json::parse(r.body).value("error", "");
  EXPECT_EQ(error.rfind("config: " + line, 0), 0u) << error;
  EXPECT_EQ(error.find('\n'), std::string::npos) << error;
}

TEST(StudioRefusals, TheConfigCheckRefusesMoreSampledFramesThanTheLoop) {
  RefusalStudio s;
  const ApiResponse r = s.post("/api/config/check", {{"config", refusal_config(kInMotionTooLong)}});
  expect_refused_with(r, "/objective/frames = 20: must be at most the loop's 10 frames (/objective/loop)");
  EXPECT_EQ(Json::parse(r.body).value("pointer", ""), "/objective/frames");
}

// With the render's size given, what the objective refuses for that size is known before the
// guide is read: the check says so, as the start would.
TEST(StudioRefusals, TheConfigCheckRefusesASigmaTooWideForTheGivenSize) {
  RefusalStudio s;
  const ApiResponse r = s.post("/api/config/check", {{"config", refusal_config(kSigmaTooWide)}});
  expect_refused_with(r, "/objective/sigma = 30: must be at most 10.666666666666666 for a 32x24 render");
  EXPECT_EQ(Json::parse(r.body).value("pointer", ""), "/objective/sigma");
  const Json base = {
      {"objective",
       {{"type", "in_motion"}, {"frames", 2}, {"loop", 10}, {"base", {{"type", "density"}, {"sigma", 11}}}}}};
  const ApiResponse b = s.post("/api/config/check", {{"config", refusal_config(base)}});
  expect_refused_with(b, "/objective/base/sigma = 11: must be at most 10.666666666666666 for a 32x24 render");
  EXPECT_EQ(Json::parse(b.body).value("pointer", ""), "/objective/base/sigma");
  // Within the frame: ok.
  const Json fits = {{"objective", {{"type", "density"}, {"sigma", 10}}}};
  EXPECT_EQ(s.post("/api/config/check", {{"config", refusal_config(fits)}}).status, 200);
}

TEST(StudioRefusals, ARunRefusedByItsObjectiveOrStopRuleLeavesNothingBehind) {
  RefusalStudio s;
  const std::pair<Json, std::string> cases[] = {
      {kInMotionTooLong, "/objective/frames = 20: must be at most the loop's 10"},
      {kSigmaTooWide, "/objective/sigma = 30: must be at most 10.666666666666666 for a 32x24 render"},
      {{{"objective", {{"type", "in_motion"}, {"base", {{"type", "nope"}}}}}}, "/objective/base/type = \"nope\""},
      {{{"size", {2048, 1536}},
        {"guide", {{"path", "guides/strokes.png"}, {"aspect", "stretch"}}},
        {"objective", {{"type", "in_motion"}, {"frames", 1024}, {"loop", 2000}}}},
       "/objective/frames = 1024: 1024 frames' states"},
      {{{"stop", {{"converge_window_s", 0}}}}, "/stop/converge_window_s = 0: must be > 0"},
      {{{"stop", {{"converge_threshold", 1}}}}, "/stop/converge_threshold = 1: must be in [0, 1)"},
  };
  for (const auto& [extra, line] : cases) {
    const test::Snapshot before = test::snapshot(s.ws);
    const ApiResponse r = s.post("/api/optimize", {{"config", refusal_config(extra)}, {"output", "runs/new/a.h5"}});
    expect_refused_with(r, line);
    EXPECT_THAT(test::changes(before, test::snapshot(s.ws)), ::testing::IsEmpty()) << extra.dump();
  }
}

TEST(StudioRefusals, AnAnimationRefusedByItsConfigLeavesNothingBehind) {
  RefusalStudio s;
  {
    jobs::PreparedOptimize job = jobs::prepare_optimize(
        {refusal_config(Json::object()), s.ws / "config", s.ws / "run.h5", test::ignore_warnings});
    jobs::OptimizeHooks quiet;
    quiet.quiet = true;
    jobs::run_optimize(job, quiet);
  }
  const std::pair<Json, std::string> cases[] = {
      {kInMotionTooLong, "/objective/frames = 20: must be at most the loop's 10"},
      {kSigmaTooWide, "/objective/sigma = 30: must be at most 10.666666666666666 for a 32x24 render"},
  };
  for (const auto& [extra, line] : cases) {
    const test::Snapshot before = test::snapshot(s.ws);
    const Json body = {{"run", "run.h5"},
                       {"config", refusal_config(extra)},
                       {"frames", 2},
                       {"output", "renders/new/frames"},
                       {"video", "videos/new/a.mp4"}};
    expect_refused_with(s.post("/api/animate", body), line);
    EXPECT_THAT(test::changes(before, test::snapshot(s.ws)), ::testing::IsEmpty()) << extra.dump();
  }
}

// An upload the loader refuses, of a kind the studio does not take, or a config saved over an
// existing one: the folders the path named are not left behind either.
TEST(StudioRefusals, ARefusedUploadOrSaveLeavesNoFolder) {
  RefusalStudio s;
  test::write_text(s.ws / "kept.json", "{}");
  const test::Snapshot before = test::snapshot(s.ws);
  const auto upload = [&](const std::string& path, const std::string& body) {
    return s.studio->handle(ApiRequest{"POST", "/api/upload", {{"path", path}}, body});
  };
  EXPECT_EQ(upload("new/guides/bad.png", "not a png").status, 400);
  EXPECT_EQ(upload("new/shapes/bad.glb", "not a glb").status, 400);
  EXPECT_EQ(upload("new/notes/a.txt", "text").status, 415);
  EXPECT_EQ(upload("new/configs/a.json", "[1]").status, 400);
  EXPECT_EQ(s.post("/api/config/save", {{"path", "new/x.pattern.json"}, {"config", Json::object()}}).status, 409);
  EXPECT_THAT(test::changes(before, test::snapshot(s.ws)), ::testing::IsEmpty());
}

}  // namespace
}  // namespace lp
