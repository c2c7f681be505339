// The studio's API without a socket (app/studio/studio.h): paths confined to the workspace,
// bad requests refused with their 4xx and one line, uploads checked by the CLI's loaders, and
// pause/stop of a run: a paused and resumed run writes the bits an unwatched run writes, and does
// not spend its max_seconds while paused; the page's controls are `lightplan options --json`.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include "app/jobs/optimize_job.h"
#include "app/studio/studio.h"
#include "app/sweep/run_file.h"
#include "framework/track/hdf5_read.h"
#include "support/job_sinks.h"
#include "support/test_support.h"

namespace lp {
namespace {

namespace fs = std::filesystem;
using studio::ApiRequest;
using studio::ApiResponse;
using studio::Studio;
using studio::StudioOptions;

struct Fixture {
  test::TempDir dir;
  fs::path ws = dir / "ws";
  fs::path outside = dir / "outside";
  std::unique_ptr<Studio> studio;

  explicit Fixture(StudioOptions o = {}) {
    fs::create_directories(ws / "guides");
    fs::create_directories(outside);
    fs::copy_file(test::source_dir() / "experiments/assets/strokes.png", ws / "guides/strokes.png");
    fs::copy_file(test::source_dir() / "experiments/assets/strokes.png", outside / "secret.png");
    test::write_text(outside / "secret.json", "{\"secret\": 1}");
    o.workspace = ws;
    studio = std::make_unique<Studio>(o);
  }

  ApiResponse get(const std::string& path, std::multimap<std::string, std::string> params = {}) {
    return studio->handle(ApiRequest{"GET", path, std::move(params), ""});
  }
  ApiResponse post(const std::string& path, const std::string& body,
                   std::multimap<std::string, std::string> params = {}) {
    return studio->handle(ApiRequest{"POST", path, std::move(params), body});
  }
};

Json body_of(const ApiResponse& r) { return Json::parse(r.body); }
std::string error_of(const ApiResponse& r) { return body_of(r).value("error", ""); }

TEST(Studio, PathsThatLeaveTheWorkspaceAreRefused) {
  Fixture f;
  fs::create_symlink(f.outside / "secret.json", f.ws / "link.json");
  fs::create_symlink(f.outside, f.ws / "linkdir");
  for (const std::string& p :
       std::vector<std::string>{"../outside/secret.json", "guides/../../outside/secret.json",
                                (f.outside / "secret.json").string(), "link.json", "linkdir/secret.json"}) {
    const ApiResponse r = f.get("/api/file", {{"path", p}});
    EXPECT_EQ(r.status, 403) << p << ": " << r.body;
    EXPECT_EQ(r.body.find("secret\": 1"), std::string::npos) << p;
  }
  EXPECT_EQ(f.get("/api/file", {{"path", "nothing.json"}}).status, 404);
  EXPECT_EQ(f.get("/api/file", {{"path", std::string("a\0b", 3)}}).status, 400);
  // Uploads and saved configs through the same escapes write nothing outside.
  for (const std::string& p : std::vector<std::string>{"../outside/evil.json", (f.outside / "evil.json").string(),
                                                       "linkdir/evil.json", "link.json"}) {
    EXPECT_EQ(f.post("/api/upload", "{}", {{"path", p}, {"overwrite", "1"}}).status, 403) << p;
    EXPECT_EQ(f.post("/api/config/save", Json{{"path", p}, {"config", Json::object()}}.dump()).status, 403) << p;
  }
  EXPECT_FALSE(fs::exists(f.outside / "evil.json"));
  EXPECT_EQ(test::read_text(f.outside / "secret.json"), "{\"secret\": 1}");
  // A guide named by a config must be in the workspace too.
  const Json outside_guide = {{"config", {{"guide", (f.outside / "secret.png").string()}}}};
  const ApiResponse r = f.post("/api/config/check", outside_guide.dump());
  EXPECT_EQ(r.status, 403) << r.body;
  EXPECT_EQ(f.get("/api/guide", {{"path", "../outside/secret.png"}}).status, 403);
}

TEST(Studio, MalformedRequestsGetA4xxWithOneLine) {
  StudioOptions o;
  o.max_body = 1000;
  o.max_upload = 2000;
  Fixture f(o);
  EXPECT_EQ(f.get("/api/nothing").status, 404);
  EXPECT_EQ(f.post("/api/info", "").status, 405);
  EXPECT_EQ(f.studio->handle(ApiRequest{"DELETE", "/api/info", {}, ""}).status, 405);
  const ApiResponse malformed = f.post("/api/config/check", "{\"config\": ");
  EXPECT_EQ(malformed.status, 400);
  EXPECT_NE(error_of(malformed).find("request body: malformed JSON at line 1"), std::string::npos) << malformed.body;
  EXPECT_EQ(f.post("/api/config/check", "[1]").status, 400);
  EXPECT_EQ(f.post("/api/config/check", std::string(1001, ' ')).status, 413);
  EXPECT_EQ(f.post("/api/upload", std::string(2001, 'x'), {{"path", "a.png"}}).status, 413);
  EXPECT_EQ(f.get("/api/jobs/99").status, 404);
  EXPECT_EQ(f.get("/api/jobs/abc/frames/x").status, 404);
  EXPECT_EQ(f.get("/api/runs/curve").status, 400);
  EXPECT_EQ(f.get("/api/guide", {{"path", "guides/strokes.png"}, {"channel", "purple"}}).status, 400);
}

TEST(Studio, AFileThatIsNoRunFileIsA400OnEveryRunEndpoint) {
  // Found by the studio fuzz target: an uploaded file of any name, read as a run, was a 500
  // ("internal error: HDF5: cannot open the file (file signature not found)").
  Fixture f;
  test::write_text(f.ws / "notarun.h5", "not HDF5 at all");
  test::write_text(f.ws / "run.h0$snapshot=0ide", "neither");
  for (const std::string& p : {std::string("notarun.h5"), std::string("run.h0$snapshot=0ide")}) {
    for (const auto& [path, extra] : std::vector<std::pair<std::string, std::string>>{{"/api/runs/pattern.png", ""},
                                                                                      {"/api/runs/pattern.png", "0"},
                                                                                      {"/api/runs/curve", ""},
                                                                                      {"/api/runs/detail", ""}}) {
      std::multimap<std::string, std::string> params = {{"path", p}};
      if (!extra.empty()) params.emplace("snapshot", extra);
      const ApiResponse r = f.get(path, params);
      SCOPED_TRACE(path + " " + p + (extra.empty() ? "" : " snapshot " + extra));
      EXPECT_LT(r.status, 500) << r.body;
      if (r.status >= 400) {
        EXPECT_FALSE(error_of(r).empty()) << r.body;
      }
      if (path != "/api/runs/detail") {  // detail answers 200 with "status": "unreadable"
        EXPECT_EQ(r.status, 400) << r.body;
      }
    }
  }
}

TEST(Studio, UploadsAreCheckedByTheLoadersBeforeTheyAppear) {
  Fixture f;
  const std::string png = test::read_text(f.ws / "guides/strokes.png");
  const ApiResponse ok = f.post("/api/upload", png, {{"path", "uploads/plan.png"}});
  ASSERT_EQ(ok.status, 201) << ok.body;
  EXPECT_GT(body_of(ok)["z_lb"].get<double>(), 0.0);
  EXPECT_EQ(f.post("/api/upload", png, {{"path", "uploads/plan.png"}}).status, 409);  // no overwrite unasked

  const ApiResponse text = f.post("/api/upload", "hello, not an image", {{"path", "uploads/fake.png"}});
  EXPECT_EQ(text.status, 400);
  EXPECT_EQ(error_of(text).rfind("uploads/fake.png: ", 0), 0u) << text.body;
  const ApiResponse truncated = f.post("/api/upload", png.substr(0, png.size() / 3), {{"path", "uploads/cut.png"}});
  EXPECT_EQ(truncated.status, 400) << truncated.body;
  const ApiResponse shape = f.post("/api/upload", "{\"asset\": {}}", {{"path", "uploads/leaf.gltf"}});
  EXPECT_EQ(shape.status, 400) << shape.body;
  EXPECT_EQ(error_of(shape).find(".studio"), std::string::npos) << "names the scratch copy: " << shape.body;
  EXPECT_EQ(f.post("/api/upload", "x", {{"path", "uploads/x.exe"}}).status, 415);
  EXPECT_FALSE(fs::exists(f.ws / "uploads/fake.png"));
  EXPECT_FALSE(fs::exists(f.ws / "uploads/cut.png"));
  EXPECT_FALSE(fs::exists(f.ws / "uploads/leaf.gltf"));
  EXPECT_FALSE(fs::exists(f.ws / ".studio") && !fs::is_empty(f.ws / ".studio"));
  for (const auto& e : fs::directory_iterator(f.ws / "uploads"))  // a shape loads under a hidden name beside its target
    EXPECT_NE(e.path().filename().string().front(), '.') << "left behind: " << e.path();
}

// Issue 28: FBX and the other assimp formats upload as shapes, through the same loader.
TEST(Studio, AssimpShapesUploadWithTheirWarningsOrTheirError) {
  Fixture f;
  const std::string fbx = test::read_text(test::source_dir() / "tests/data/shapes/assimp/FBX/box.fbx");
  const ApiResponse ok = f.post("/api/upload", fbx, {{"path", "uploads/box.fbx"}});
  ASSERT_EQ(ok.status, 201) << ok.body;
  // The warning names the upload as the page knows it, not the scratch copy it was checked as.
  ASSERT_FALSE(body_of(ok)["warnings"].empty()) << ok.body;
  EXPECT_EQ(body_of(ok)["warnings"][0].get<std::string>(), "uploads/box.fbx: materials ignored (1)") << ok.body;
  EXPECT_TRUE(fs::exists(f.ws / "uploads/box.fbx"));
  const ApiResponse bad = f.post("/api/upload", "ply\nformat ascii 1.0\nelement face 2000000000\nend_header\n",
                                 {{"path", "uploads/huge.ply"}});
  EXPECT_EQ(bad.status, 400) << bad.body;
  EXPECT_EQ(error_of(bad).rfind("uploads/huge.ply: PLY header", 0), 0u) << bad.body;
  EXPECT_FALSE(fs::exists(f.ws / "uploads/huge.ply"));
}

TEST(Studio, ConfigErrorsAreTheReadersLineWithTheirPointer) {
  Fixture f;
  const Json bad = {{"config", {{"guide", "guides/strokes.png"}, {"stop", {{"max_seconds", -1}}}}}};
  const ApiResponse r = f.post("/api/config/check", bad.dump());
  ASSERT_EQ(r.status, 400);
  EXPECT_EQ(body_of(r)["pointer"], "/stop/max_seconds");
  EXPECT_EQ(error_of(r).rfind("config: /stop/max_seconds", 0), 0u) << r.body;
  const Json unknown = {{"config", {{"strategy", {{"type", "cell_heuristic"}, {"lambda_cre", 2}}}}}};
  const ApiResponse u = f.post("/api/config/check", unknown.dump());
  EXPECT_EQ(u.status, 400);
  EXPECT_EQ(body_of(u)["pointer"].get<std::string>().rfind("/strategy", 0), 0u) << u.body;
  const Json good = {{"config", {{"guide", "guides/strokes.png"}}}};
  const ApiResponse g = f.post("/api/config/check", good.dump());
  ASSERT_EQ(g.status, 200) << g.body;
  EXPECT_EQ(body_of(g)["layers"][0]["guide"], "guides/strokes.png");
  const ApiResponse guide = f.get("/api/guide", {{"path", "guides/strokes.png"}});
  ASSERT_EQ(guide.status, 200) << guide.body;
  const double lb = body_of(guide)["z_lb"];
  EXPECT_GT(lb, 0.0);
  EXPECT_LT(lb, 0.5);
}

jobs::OptimizeHooks quiet_hooks() {
  jobs::OptimizeHooks h;
  h.quiet = true;
  return h;
}

std::vector<double> z_curve(const fs::path& run) {
  h5::Handle file = h5::open_reader(run);
  return h5::read_iteration_column(file, "", "z_reference");
}

Json wait_done(Studio& s, const std::string& id, double seconds) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  Json st;
  do {
    st = s.job_state(*s.job(id));
    if (st["state"] != "running") break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  } while (std::chrono::steady_clock::now() < until);
  return st;
}

const Json kRunConfig = {{"guide", "guides/strokes.png"},
                         {"size", {96, 72}},
                         {"seed", 7},
                         {"threads", 2},
                         {"stop", {{"max_seconds", 0}, {"max_iterations", 120}}},
                         {"track", {{"preview", false}}}};

// A job's warnings (a shape's, here) are data in its state, workspace-relative, where the CLI
// prints them; they were printed on the studio's stderr, where the page never saw them.
TEST(Studio, AJobsWarningsAreInItsState) {
  Fixture f;
  fs::create_directories(f.ws / "shapes");
  fs::copy_file(test::source_dir() / "tests/data/shapes/assimp/FBX/box.fbx", f.ws / "shapes/box.fbx");
  Json config = kRunConfig;
  config["shapes"] = {"shapes/box.fbx"};
  config["stop"] = {{"max_iterations", 2}};
  const ApiResponse started = f.post("/api/optimize", Json{{"config", config}, {"output", "runs/warned.h5"}}.dump());
  ASSERT_EQ(started.status, 201) << started.body;
  const Json done = wait_done(*f.studio, body_of(started)["id"], 60);
  ASSERT_EQ(done["warnings"].size(), 1u) << done.dump();
  EXPECT_EQ(done["warnings"][0].get<std::string>(), "shapes/box.fbx: materials ignored (1)") << done.dump();
}

TEST(Studio, PauseHoldsTheSearchExactly) {
  Fixture f;
  // The unwatched run: the CLI's own job, no studio observer.
  {
    jobs::PreparedOptimize job =
        jobs::prepare_optimize({kRunConfig, f.ws / "config", f.ws / "plain.h5", test::ignore_warnings});
    jobs::run_optimize(job, quiet_hooks());
  }
  const ApiResponse started =
      f.post("/api/optimize", Json{{"config", kRunConfig}, {"output", "runs/paused.h5"}}.dump());
  ASSERT_EQ(started.status, 201) << started.body;
  const std::string id = body_of(started)["id"];
  ASSERT_EQ(f.post("/api/jobs/" + id + "/pause", "").status, 200);
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const Json a = f.studio->job_state(*f.studio->job(id));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  const Json b = f.studio->job_state(*f.studio->job(id));
  EXPECT_TRUE(b["paused"].get<bool>());
  EXPECT_EQ(a["iteration"], b["iteration"]);
  EXPECT_EQ(a["z_reference"], b["z_reference"]);
  EXPECT_LT(b["iteration"].get<long long>(), 119) << "the run ended before the pause held it";
  ASSERT_EQ(f.post("/api/jobs/" + id + "/resume", "").status, 200);
  const Json done = wait_done(*f.studio, id, 120);
  ASSERT_EQ(done["state"], "done") << done.dump();
  const std::vector<double> plain = z_curve(f.ws / "plain.h5"), paused = z_curve(f.ws / "runs/paused.h5");
  ASSERT_EQ(plain.size(), 120u);
  ASSERT_EQ(paused.size(), plain.size());
  for (std::size_t i = 0; i < plain.size(); ++i) ASSERT_EQ(plain[i], paused[i]) << "iteration " << i;
  // The live curve the page was sent is the run file's.
  const Json all = f.studio->job_state(*f.studio->job(id), -2);
  ASSERT_EQ(all["points"].size(), 121u);  // the starting pattern, then every iteration
  for (std::size_t i = 0; i < plain.size(); ++i) ASSERT_EQ(all["points"][i + 1][2].get<double>(), plain[i]);
  EXPECT_EQ(f.get("/api/jobs/" + id + "/reference.png").content_type, "image/png");
}

TEST(Studio, StopClosesTheRunFileAsCtrlCDoes) {
  Fixture f;
  Json config = kRunConfig;
  config["stop"] = {{"max_seconds", 0}, {"max_iterations", 0}};
  config["objective"] = {{"type", "mean_abs"}};  // its z_LB is known: the list shows z / z_LB
  const ApiResponse started = f.post("/api/optimize", Json{{"config", config}, {"output", "runs/stopped.h5"}}.dump());
  ASSERT_EQ(started.status, 201) << started.body;
  const std::string id = body_of(started)["id"];
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(f.post("/api/jobs/" + id + "/pause", "").status, 200);
  ASSERT_EQ(f.post("/api/jobs/" + id + "/stop", "").status, 200);  // a paused run stops too
  const Json done = wait_done(*f.studio, id, 60);
  EXPECT_EQ(done["state"], "stopped") << done.dump();
  const RunFileInfo info = read_run_file(f.ws / "runs/stopped.h5", 0);
  EXPECT_EQ(info.status, "stopped");
  EXPECT_EQ(info.stop_reason, "interrupted");
  EXPECT_TRUE(fs::exists(f.ws / "runs/stopped.pattern.json"));
  // The runs list shows it, and its curve and pattern open.
  const Json runs = body_of(f.get("/api/runs"));
  ASSERT_EQ(runs["runs"].size(), 1u) << runs.dump();
  EXPECT_EQ(runs["runs"][0]["status"], "stopped");
  EXPECT_GT(runs["runs"][0]["z_ratio"].get<double>(), 1.0);
  EXPECT_EQ(done["z_lb"][0].get<double>(),
            runs["runs"][0]["z_lb"].get<double>());  // the objective's own bound, live and recorded
  const Json curve = body_of(f.get("/api/runs/curve", {{"path", "runs/stopped.h5"}}));
  EXPECT_EQ(curve["rows"].get<long long>(), info.iterations);
  EXPECT_EQ(f.get("/api/runs/pattern.png", {{"path", "runs/stopped.h5"}}).status, 200);
  EXPECT_EQ(f.get("/api/runs/pattern.png", {{"path", "runs/stopped.h5"}, {"snapshot", "0"}}).status, 200);
}

TEST(Studio, PreviewRendersFramesInMemoryAndWritesNothing) {
  Fixture f;
  {
    jobs::PreparedOptimize job =
        jobs::prepare_optimize({kRunConfig, f.ws / "config", f.ws / "run.h5", test::ignore_warnings});
    jobs::run_optimize(job, quiet_hooks());
  }
  const auto before = test::count_files(f.ws);
  const ApiResponse started =
      f.post("/api/preview", Json{{"run", "run.h5"}, {"config", kRunConfig}, {"frames", 12}}.dump());
  ASSERT_EQ(started.status, 201) << started.body;
  const std::string id = body_of(started)["id"];
  const Json done = wait_done(*f.studio, id, 60);
  ASSERT_EQ(done["state"], "done") << done.dump();
  EXPECT_EQ(done["frames_done"], 12);
  EXPECT_EQ(f.get("/api/jobs/" + id + "/frames/11.png").status, 200);
  EXPECT_EQ(f.get("/api/jobs/" + id + "/frames/12.png").status, 404);
  EXPECT_EQ(test::count_files(f.ws), before);
  // A render writes the CLI's outputs into the workspace.
  const ApiResponse render = f.post(
      "/api/animate", Json{{"run", "run.h5"}, {"config", kRunConfig}, {"frames", 3}, {"output", "renders/a"}}.dump());
  ASSERT_EQ(render.status, 201) << render.body;
  const Json rendered = wait_done(*f.studio, body_of(render)["id"], 60);
  ASSERT_EQ(rendered["state"], "done") << rendered.dump();
  EXPECT_TRUE(fs::exists(f.ws / "renders/a/frame.0003.png"));
  EXPECT_TRUE(fs::exists(f.ws / "renders/a/animation.h5"));
}

TEST(Studio, APausedRunDoesNotSpendItsMaxSeconds) {
  Fixture f;
  Json config = kRunConfig;
  config["stop"] = {{"max_seconds", 1.0}, {"max_iterations", 0}};
  const auto t0 = std::chrono::steady_clock::now();
  const ApiResponse started = f.post("/api/optimize", Json{{"config", config}, {"output", "runs/timed.h5"}}.dump());
  ASSERT_EQ(started.status, 201) << started.body;
  const std::string id = body_of(started)["id"];
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ASSERT_EQ(f.post("/api/jobs/" + id + "/pause", "").status, 200);
  std::this_thread::sleep_for(std::chrono::milliseconds(1500));
  const Json held = f.studio->job_state(*f.studio->job(id));
  ASSERT_EQ(held["state"], "running") << held.dump();
  ASSERT_EQ(f.post("/api/jobs/" + id + "/resume", "").status, 200);
  const Json done = wait_done(*f.studio, id, 60);
  const double real = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(done["state"], "done") << done.dump();
  const RunFileInfo info = read_run_file(f.ws / "runs/timed.h5", 0);
  EXPECT_EQ(info.stop_reason, "time limit");
  // The 1.5 s held are not on the run's clock: it ran its whole second after the resume, and its
  // records' wall_s never counted the pause (on the steady clock they would pass 1.5 s).
  EXPECT_GE(real, 2.3);
  h5::Handle file = h5::open_reader(f.ws / "runs/timed.h5");
  const std::vector<double> wall = h5::read_vector<double>(file, "/iterations/wall_s", H5T_NATIVE_DOUBLE);
  ASSERT_FALSE(wall.empty());
  EXPECT_GE(wall.back(), 0.9);
  EXPECT_LT(wall.back(), 1.45);
}

TEST(Studio, ARunEndsOnceConvergedAsTheCliDoes) {
  Fixture f;
  Json config = kRunConfig;
  config["stop"] = {{"max_seconds", 60}};  // bound by time only: the convergence rule applies
  const ApiResponse started = f.post("/api/optimize", Json{{"config", config}, {"output", "runs/converged.h5"}}.dump());
  ASSERT_EQ(started.status, 201) << started.body;
  const Json done = wait_done(*f.studio, body_of(started)["id"], 60);
  ASSERT_EQ(done["state"], "done") << done.dump();
  const RunFileInfo info = read_run_file(f.ws / "runs/converged.h5", 0);
  EXPECT_EQ(info.stop_reason, "converged (no improvement)");
  h5::Handle file = h5::open_reader(f.ws / "runs/converged.h5");
  const std::vector<double> wall = h5::read_vector<double>(file, "/iterations/wall_s", H5T_NATIVE_DOUBLE);
  ASSERT_FALSE(wall.empty());
  EXPECT_GE(wall.back(), 2.0);  // never before its 2 s window
  EXPECT_LT(wall.back(), 50.0);
}

TEST(Studio, TheControlsAreTheListingOfLightplanOptions) {
  Fixture f;
  const ApiResponse r = f.get("/api/options");
  ASSERT_EQ(r.status, 200);
  const auto cli = test::run_cli({"options", "--json"});
  ASSERT_EQ(cli.exit_code, 0) << cli.err;
  EXPECT_EQ(body_of(r), Json::parse(cli.out));
  EXPECT_EQ(body_of(r)["version"], 1);
}

}  // namespace
}  // namespace lp
