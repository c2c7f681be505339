// Issue #29, items 1 and 3: what every reader of run files does with a file that is damaged (one
// flipped byte held replay, animate and export inside HDF5's open for minutes, and froze the
// studio) or that reaches outside itself (an external link answered the studio with another
// file's data). Each is refused within a second: one line and exit 2, or the studio's 4xx.
#include <gtest/gtest.h>

#include <hdf5.h>

#include <chrono>
#include <fstream>

#include "app/studio/studio.h"
#include "framework/image/image.h"
#include "framework/image/image_io.h"
#include "framework/track/hdf5_util.h"
#include "tests/support/hostile.h"

namespace lp {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using studio::ApiRequest;
using studio::ApiResponse;

double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// A damaged file is refused at once: well under a second of work (docs/limits.md). The bound is
// the process as a whole, whose start alone took 2.6 s on a CI machine loaded 6 times over.
constexpr double kRefuseSeconds = 10.0;

// A real run file from the CLI: a few hundred iterations on a small guide.
fs::path make_run(const test::TempDir& dir) {
  Image guide(64, 64, 1);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) guide.row(y)[x] = (x / 16 + y / 16) % 2 ? 0.9f : 0.1f;
  write_image(dir / "guide.png", guide);
  const fs::path run = dir / "run.h5";
  const test::CliResult r =
      test::run_cli({"optimize", "--guide", (dir / "guide.png").string(), "--shapes", "builtin:circle", "--threads",
                     "1", "--quiet", "--max-iterations", "300", "-o", run.string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return run;
}

void flip_byte(const fs::path& path, std::streamoff offset) {
  std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
  f.seekg(offset);
  char c = 0;
  f.get(c);
  f.seekp(offset);
  f.put(static_cast<char>(c ^ 0xff));
}

// Every command that reads a run file, bounded by `timeout` so a hang fails instead of waiting.
std::vector<std::vector<std::string>> readers(const test::TempDir& dir, const fs::path& run) {
  return {{"replay", run.string(), "-o", (dir / "r.gif").string()},
          {"animate", run.string(), "--frames", "2", "-o", (dir / "frames").string()},
          {"export", run.string(), "-o", (dir / "scene.glb").string()}};
}

test::CliResult run_bounded(const std::vector<std::string>& args) {
  std::vector<std::string> all = {"-s", "KILL", "30", LIGHTPLAN_BINARY};
  all.insert(all.end(), args.begin(), args.end());
  return test::run_program("/usr/bin/timeout", all);
}

void expect_refused_quickly(const std::vector<std::string>& args, const std::string& contains) {
  SCOPED_TRACE(args[0] + " " + args[1]);
  const auto t0 = Clock::now();
  const test::CliResult r = run_bounded(args);
  const double took = since(t0);
  test::expect_error(r, 2, args[1] + ": ", contains);
  EXPECT_LT(took, kRefuseSeconds) << "refused after " << took << " s";
}

TEST(RunFileReaders, AFlippedByteInTheSuperblockIsRefusedWithinASecond) {
  test::TempDir dir;
  const fs::path good = make_run(dir);
  // Byte 47 is the superblock's checksum: the SWMR open retried it with doubling sleeps.
  const fs::path bad = dir / "bad.h5";
  fs::copy_file(good, bad);
  flip_byte(bad, 47);
  for (const auto& args : readers(dir, bad)) expect_refused_quickly(args, "cannot be opened as HDF5");
}

TEST(RunFileReaders, FlippedBytesAndTruncationsNeverHoldAReader) {
  test::TempDir dir;
  const fs::path good = make_run(dir);
  const auto size = static_cast<std::streamoff>(fs::file_size(good));
  // The superblock, object headers and B-tree nodes in the first pages, and the middle (each
  // command costs a process start: 42 of them took 170 s on a loaded machine, so a few).
  for (const std::streamoff offset : {std::streamoff(60), std::streamoff(700), std::streamoff(3000), size / 2}) {
    for (const bool truncate : {false, true}) {
      const fs::path bad = dir / "bad.h5";
      fs::remove(bad);
      fs::copy_file(good, bad);
      if (truncate) fs::resize_file(bad, static_cast<std::uintmax_t>(offset));
      else flip_byte(bad, offset);
      for (const auto& args : readers(dir, bad)) {
        SCOPED_TRACE(args[0] + (truncate ? " cut at " : " byte flipped at ") + std::to_string(offset));
        const auto t0 = Clock::now();
        const test::CliResult r = run_bounded(args);
        EXPECT_LT(since(t0), kRefuseSeconds);
        // A flip in bytes nobody reads may leave the file good; anything else is refused on one line.
        if (r.exit_code != 0) test::expect_error(r, 2, "", "");
      }
    }
  }
}

TEST(RunFileReaders, TheStudioRefusesADamagedRunWithoutStalling) {
  test::TempDir dir;
  const fs::path good = make_run(dir);
  const fs::path ws = dir / "ws";
  fs::create_directories(ws / "runs");
  fs::copy_file(good, ws / "runs/good.h5");
  fs::copy_file(good, ws / "runs/bad.h5");
  flip_byte(ws / "runs/bad.h5", 47);
  studio::StudioOptions o;
  o.workspace = ws;
  studio::Studio s(o);
  for (const std::string path : {"/api/runs/detail", "/api/runs/curve", "/api/runs/pattern.png"}) {
    const auto t0 = Clock::now();
    const ApiResponse r = s.handle(ApiRequest{"GET", path, {{"path", "runs/bad.h5"}}, ""});
    EXPECT_LT(since(t0), kRefuseSeconds) << path;
    EXPECT_LT(r.status, 500) << path << ": " << r.body;
    if (path != "/api/runs/detail") {
      EXPECT_EQ(r.status, 400) << path << ": " << r.body;
    }
  }
  const auto t0 = Clock::now();
  const ApiResponse list = s.handle(ApiRequest{"GET", "/api/runs", {}, ""});
  EXPECT_LT(since(t0), kRefuseSeconds);
  EXPECT_EQ(list.status, 200) << list.body;
  EXPECT_NE(list.body.find("runs/good.h5"), std::string::npos) << list.body;
}

}  // namespace
}  // namespace lp
