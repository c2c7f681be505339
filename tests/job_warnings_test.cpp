// Warnings travel as data (issue 27, item 1): every job requires a sink, so none prints by
// default where its caller cannot see it, and the studio's animate job keeps a warning said
// after its preparation in the job's state, as it keeps one said while preparing.
#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>
#include <string>

#include "app/jobs/animate_job.h"
#include "app/jobs/export_job.h"
#include "app/jobs/optimize_job.h"
#include "app/jobs/shapes_of.h"
#include "app/studio/studio.h"
#include "app/sweep/runner.h"
#include "support/job_sinks.h"
#include "support/test_support.h"

namespace lp {
namespace {

namespace fs = std::filesystem;

TEST(JobWarnings, EveryJobRefusesARequestWithoutASinkBeforeItReadsAnything) {
  const Json config = {{"size", {16, 16}}};
  EXPECT_THROW(jobs::prepare_optimize({config, {}, {}, WarnFn{}}), std::logic_error);
  EXPECT_THROW(jobs::prepare_animation(jobs::AnimateRequest{}), std::logic_error);
  EXPECT_THROW(jobs::run_export(jobs::ExportRequest{}), std::logic_error);
  EXPECT_THROW(load_shapes_of({"builtin:square"}, "p.json", WarnFn{}), std::logic_error);
  EXPECT_THROW(run_sweep(Experiment{}, Plan{}, SweepOptions{}), std::logic_error);
  // With one, the same request gets as far as its input.
  EXPECT_EQ(load_shapes_of({"builtin:square"}, "p.json", test::ignore_warnings).size(), 1u);
}

// It went to the studio's stderr (api_jobs.cpp set the CLI's sink once preparation was over),
// where the page never saw it.
TEST(StudioWarnings, AnAnimateJobsWarningSaidAfterPreparationIsInItsState) {
  test::TempDir dir;
  const fs::path ws = dir / "ws";
  fs::create_directories(ws / "guides");
  fs::copy_file(test::source_dir() / "experiments/assets/strokes.png", ws / "guides/strokes.png");
  Json config = {{"guide", "guides/strokes.png"}, {"size", {48, 36}}, {"track", {{"preview", false}}}};
  config["stop"] = {{"max_seconds", 0}, {"max_iterations", 10}};
  {
    jobs::PreparedOptimize run = jobs::prepare_optimize({config, ws / "config", ws / "run.h5", test::ignore_warnings});
    jobs::OptimizeHooks quiet;
    quiet.quiet = true;
    jobs::run_optimize(run, quiet);
  }
  studio::StudioOptions o;
  o.workspace = ws;
  studio::Studio s(o);
  const studio::ApiResponse started =
      s.handle({"POST", "/api/preview", {}, Json{{"run", "run.h5"}, {"config", config}, {"frames", 2}}.dump()});
  ASSERT_EQ(started.status, 201) << started.body;
  const std::shared_ptr<studio::Job> job = s.job(Json::parse(started.body)["id"]);
  ASSERT_TRUE(job);
  job->thread.join();  // the frames are done; what the job keeps stays
  const auto prepared = std::static_pointer_cast<jobs::PreparedAnimation>(job->work);
  prepared->request.warn((ws / "run.h5").string() + ": said late");
  const Json state = s.job_state(*job);
  ASSERT_EQ(state["state"], "done") << state.dump();
  ASSERT_EQ(state["warnings"].size(), 1u) << state.dump();
  EXPECT_EQ(state["warnings"][0], "run.h5: said late");  // workspace-relative, as the others
}

}  // namespace
}  // namespace lp
