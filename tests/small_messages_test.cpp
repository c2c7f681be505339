// Issue #29, items 20 and 18: the smaller messages. Each was a second line from another program,
// the wrong reason, a scratch or placeholder name, or a cut-off name:
//   replay -o /proc/x.gif: ffmpeg's own line, then ours;   sweep on a FIFO: "no such file";
//   snapshot=-1: "layer '-1'";   /api/jobs/%00/stop: "no job '";   an output folder "x/.folder";
//   an uploaded .gltf beside its .bin: "cannot read .studio/upload-PID-N/...".
#include <gtest/gtest.h>

#include <sys/stat.h>

#include "app/studio/studio.h"
#include "tests/support/gltf_builder.h"
#include "tests/support/hostile.h"

namespace lp {
namespace {

namespace fs = std::filesystem;
using studio::ApiRequest;
using studio::ApiResponse;

std::string error_of(const ApiResponse& r) { return Json::parse(r.body).value("error", ""); }

// A short run in `dir`, its guide beside it (so a studio whose workspace holds it may animate it).
fs::path make_run(const fs::path& dir) {
  const fs::path run = dir / "run.h5";
  fs::copy_file(test::source_dir() / "experiments/assets/strokes.png", dir / "guide.png",
                fs::copy_options::overwrite_existing);
  const test::CliResult r =
      // Started empty: the guide start's thousands of instances leave a run this short no room
      // under the size cap for a snapshot, and replay needs one.
      test::run_cli({"optimize", "--guide", (dir / "guide.png").string(), "--shapes", "builtin:circle", "--threads",
                     "1", "--quiet", "--max-iterations", "20", "--set", "strategy.start=empty", "-o", run.string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return run;
}

TEST(SmallMessages, ReplayIntoAFolderThatCannotHoldFilesIsOneLine) {
  test::TempDir dir;
  const fs::path run = make_run(dir.path());
  const test::CliResult r = test::run_cli({"replay", run.string(), "-o", "/proc/x.gif"});
  test::expect_error(r, 1, "/proc/x.gif: cannot write: ", "");
}

TEST(SmallMessages, ASweepOnAFifoSaysItIsOne) {
  test::TempDir dir;
  ASSERT_EQ(::mkfifo((dir / "e.json").c_str(), 0600), 0);
  const test::CliResult r = test::run_cli({"sweep", (dir / "e.json").string()});
  test::expect_error(r, 2, "sweep: EXPERIMENT.json = ", "is a FIFO (named pipe)");
}

struct Workspace {
  test::TempDir dir;
  fs::path ws = dir / "ws";
  std::unique_ptr<studio::Studio> studio;
  Workspace() {
    fs::create_directories(ws / "runs");
    studio::StudioOptions o;
    o.workspace = ws;
    studio = std::make_unique<studio::Studio>(o);
  }
  ApiResponse get(const std::string& path, std::multimap<std::string, std::string> params = {}) {
    return studio->handle(ApiRequest{"GET", path, std::move(params), ""});
  }
  ApiResponse post(const std::string& path, const std::string& body,
                   std::multimap<std::string, std::string> params = {}) {
    return studio->handle(ApiRequest{"POST", path, std::move(params), body});
  }
};

TEST(SmallMessages, ANegativeSnapshotIsCalledASnapshot) {
  Workspace w;
  make_run(w.ws / "runs");
  const ApiResponse r = w.get("/api/runs/pattern.png", {{"path", "runs/run.h5"}, {"snapshot", "-1"}});
  EXPECT_EQ(r.status, 400);
  EXPECT_EQ(error_of(r), "snapshot '-1': expected 0, 1, ...");
}

TEST(SmallMessages, ANulInTheUrlPathIsRefusedWithAMessage) {
  Workspace w;
  for (const std::string& path : {std::string("/api/jobs/\0/stop", 16), std::string("/api/info\0x", 11)}) {
    const ApiResponse r = w.post(path, "");
    EXPECT_EQ(r.status, 400);
    EXPECT_EQ(error_of(r), "URL path with a NUL character (%00): refused");
  }
}

TEST(SmallMessages, AnOutputFolderIsNamedAsGiven) {
  Workspace w;
  test::write_text(w.ws / "runs/file", "x");
  make_run(w.ws / "runs");
  const Json body = {{"config", Json::object()}, {"run", "runs/run.h5"}, {"output", "runs/file/frames"}};
  const ApiResponse r = w.post("/api/animate", body.dump());
  EXPECT_EQ(r.status / 100, 4) << r.body;
  EXPECT_EQ(error_of(r).find(".folder"), std::string::npos) << error_of(r);
  EXPECT_EQ(error_of(r).rfind("runs/file/frames: ", 0), 0u) << error_of(r);
}

TEST(SmallMessages, AnUploadedGltfReadsItsSiblingBin) {
  Workspace w;
  test::GltfBuilder b;
  const std::vector<float> quad = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  b.add_node(b.add_mesh(b.add_positions(quad), b.add_indices_u16({0, 1, 2, 0, 2, 3})));
  fs::create_directories(w.ws / "shapes");
  const ApiResponse bin = w.post("/api/upload", b.bin(), {{"path", "shapes/quad.bin"}});
  EXPECT_EQ(bin.status, 415);  // a .bin alone is no upload: it comes with its .gltf
  test::write_text(w.ws / "shapes/quad.bin", b.bin());
  const ApiResponse r = w.post("/api/upload", b.gltf_text("quad.bin"), {{"path", "shapes/quad.gltf"}});
  EXPECT_EQ(r.status, 201) << r.body;
  EXPECT_TRUE(fs::exists(w.ws / "shapes/quad.gltf"));
  // Without it, the message names the upload's own folder, not a scratch one.
  const ApiResponse missing = w.post("/api/upload", b.gltf_text("none.bin"), {{"path", "shapes/none.gltf"}});
  EXPECT_EQ(missing.status, 400);
  EXPECT_EQ(error_of(missing).find(".studio"), std::string::npos) << error_of(missing);
  EXPECT_EQ(error_of(missing).find("upload-"), std::string::npos) << error_of(missing);
  EXPECT_EQ(error_of(missing), "shapes/none.gltf: buffer 0: external file \"none.bin\" not found in \"shapes\"");
  EXPECT_FALSE(fs::exists(w.ws / "shapes/none.gltf"));
  for (const auto& e : fs::directory_iterator(w.ws / "shapes"))
    EXPECT_EQ(e.path().filename().string().find("upload"), std::string::npos) << "left behind: " << e.path();
}

}  // namespace
}  // namespace lp
