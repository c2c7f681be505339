// Issue #18, points 2 to 4 and 10: outputs only ever replace regular files. `-o /dev/full
// --force` once turned the system's /dev/full into a regular file (as root), `--force` wrote
// over the guide, the config or the pattern, and a dangling symbolic link at -o was deleted.
// Each case: the exit code, the one error line, the inputs byte for byte, nothing else written.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include "framework/image/image.h"
#include "framework/image/image_io.h"
#include "framework/pattern/pattern_io.h"
#include "tests/support/gltf_builder.h"
#include "tests/support/hostile.h"
#include "tests/support/random_pattern.h"

namespace lp {
namespace {

namespace fs = std::filesystem;

class HostileOutputs : public ::testing::Test {
 protected:
  void SetUp() override {
    write_image(dir / "guide.png", Image(32, 24, 1, 0.5f));
    test::write_text(dir / "c.json",
                     R"({"stop": {"max_iterations": 3, "max_seconds": 0}, "track": {"preview": false}})");
    test::write_text(dir / "a.json", R"({"frames": {"preset": "ultrafast"}})");
    test::GltfBuilder b;
    b.add_node(b.add_mesh(b.add_positions({0, 0, 0, 1, 0, 0, 0, 1, 0})));
    b.add_scene({0});
    b.write_glb(dir.path(), "tri");
    Pattern p = test::random_pattern(32, 24, 5, 4, 8, 1);
    p.shapes.push_back((dir / "tri.glb").string());
    p.instances.front().shape = static_cast<int>(p.shapes.size()) - 1;
    save_pattern(dir / "p.json", p);
    ffmpeg = (dir / "ffmpeg").string();  // a stand-in that must never run
    test::write_text(ffmpeg, "#!/bin/sh\necho ran > \"$0.ran\"\nexit 1\n");
    fs::permissions(ffmpeg, fs::perms::owner_all);
  }
  std::string d(const std::string& name) const { return (dir / name).string(); }
  // Every command with its output at `out` (one argument list each).
  std::vector<std::vector<std::string>> commands(const std::string& out) const {
    return {
        {"optimize", d("c.json"), "--guide", d("guide.png"), "--quiet", "-o", out},
        {"render", d("p.json"), "-o", out},
        {"export", d("p.json"), "-o", out},
        {"score", d("p.json"), "--guide", d("guide.png"), "--aspect", "stretch", "--diff", out},
        {"animate", d("p.json"), d("a.json"), "--frames", "2", "-o", d("frames"), "--video", out, "--ffmpeg", ffmpeg},
    };
  }
  // Runs `args` with and without --force, expecting `code`, one line starting with `file` (and,
  // with --force or if `always`, holding `what`), and the folder unchanged. Without --force an
  // existing output may be refused first for existing.
  void expect_refused(std::vector<std::string> args, int code, const std::string& file, const std::string& what,
                      bool always = true) {
    for (bool force : {false, true}) {
      SCOPED_TRACE(args.front() + (force ? " --force" : ""));
      if (force) args.push_back("--force");
      const test::Snapshot before = test::snapshot(dir.path());
      test::expect_error(test::run_cli(args), code, file, always || force ? what : "");
      EXPECT_THAT(test::changes(before, test::snapshot(dir.path())), ::testing::IsEmpty());
    }
  }
  test::TempDir dir;
  std::string ffmpeg;
};

TEST_F(HostileOutputs, DevicesFifosSocketsAndFoldersAreNeverReplaced) {
  // Named .glb, which every command's output takes (export's must be a scene).
  ASSERT_EQ(::mkfifo(d("fifo.glb").c_str(), 0600), 0);
  test::make_socket(d("sock.glb"));
  fs::create_directory(d("folder.glb"));
  const bool device = test::make_char_device(d("null.glb"));
  std::vector<std::pair<std::string, std::string>> targets = {
      {"fifo.glb", "is a FIFO (named pipe); outputs only replace regular files"},
      {"sock.glb", "is a socket; outputs only replace regular files"},
      {"folder.glb", "is a folder, expected a file name"}};
  if (device) targets.push_back({"null.glb", "is a character device; outputs only replace regular files"});
  else ADD_FAILURE() << "mknod refused here: the device case is not tested";
  // Through a symbolic link, the same.
  fs::create_symlink(d("fifo.glb"), d("link-to-fifo.glb"));
  targets.push_back({"link-to-fifo.glb", "is a FIFO (named pipe)"});
  for (const auto& [name, what] : targets)
    for (const auto& args : commands(d(name))) expect_refused(args, 1, d(name) + ": cannot write: ", what);
  EXPECT_FALSE(fs::exists(ffmpeg + ".ran"));
}

TEST_F(HostileOutputs, ADanglingSymbolicLinkIsLeftAloneAndRefused) {
  fs::create_symlink(d("elsewhere/target.glb"), d("dangling.glb"));
  for (const auto& args : commands(d("dangling.glb")))
    expect_refused(args, 1,
                   d("dangling.glb") + ": cannot write: ", "is a symbolic link to a missing file; it is left alone");
  EXPECT_EQ(fs::read_symlink(d("dangling.glb")), d("elsewhere/target.glb"));
  EXPECT_FALSE(fs::exists(d("elsewhere")));
}

TEST_F(HostileOutputs, AnOutputThatIsAnInputIsRefusedBeforeAnyWork) {
  fs::create_symlink(d("guide.png"), d("guide-link.png"));
  fs::create_hard_link(d("p.json"), d("p-hardlink.json"));
  const std::string never = "; a command never writes over its inputs";
  // optimize -o guide.png would write the run file there, and its render as guide.png too.
  expect_refused({"optimize", d("c.json"), "--guide", d("guide.png"), "--quiet", "-o", d("guide.png")}, 2,
                 d("guide.png"), "is the input " + d("guide.png"), false);
  expect_refused({"optimize", d("c.json"), "--guide", d("guide.png"), "--quiet", "-o", d("c.json")}, 2, d("c.json"),
                 "is the input " + d("c.json"), false);
  expect_refused({"optimize", d("c.json"), "--guide", d("guide.png"), "--quiet", "-o", d("guide-link.h5")}, 2,
                 d("guide-link.png"), "is the input " + d("guide.png"), false);  // the render guide-link.png
  expect_refused({"render", d("p.json"), "-o", d("p.json")}, 2, d("p.json"), never, false);
  expect_refused({"render", d("p.json"), "-o", d("p-hardlink.json")}, 2, d("p-hardlink.json"),
                 "is the input " + d("p.json"), false);
  expect_refused({"export", d("p.json"), "-o", d("tri.glb")}, 2, d("tri.glb"), "is the input " + d("tri.glb"), false);
  expect_refused({"score", d("p.json"), "--guide", d("guide.png"), "--aspect", "stretch", "--diff", d("guide.png")}, 2,
                 d("guide.png"), "is the input " + d("guide.png"), false);
  expect_refused(
      {"score", d("p.json"), "--guide", d("guide-link.png"), "--aspect", "stretch", "--diff", d("guide.png")}, 2,
      d("guide.png"), "is the input " + d("guide-link.png"), false);
  // animate: a guide that is one of the frames, the config as the video.
  fs::create_directory(d("frames"));
  write_image(d("frames/frame.0002.png"), Image(32, 24, 1, 0.5f));
  expect_refused(
      {"animate", d("p.json"), d("a.json"), "--frames", "2", "-o", d("frames"), "--guide", d("frames/frame.0002.png")},
      2, d("frames/frame.0002.png"), "is the input");
  expect_refused({"animate", d("p.json"), d("a.json"), "--frames", "2", "-o", d("frames2"), "--video", d("a.json"),
                  "--ffmpeg", ffmpeg},
                 2, d("a.json"), "is the input", false);
}

TEST_F(HostileOutputs, ReplayNeverWritesOverItsRunFile) {
  const test::CliResult run =
      test::run_cli({"optimize", d("c.json"), "--guide", d("guide.png"), "--quiet", "-o", d("run.h5")});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  fs::create_hard_link(d("run.h5"), d("run.mp4"));  // a video name, the run file's inode
  expect_refused({"replay", d("run.h5"), "-o", d("run.mp4"), "--ffmpeg", ffmpeg}, 2, d("run.mp4"),
                 "is the input " + d("run.h5"), false);
  EXPECT_FALSE(fs::exists(ffmpeg + ".ran"));
}

TEST_F(HostileOutputs, AnUnwritableOutputFolderIsAnOutputError) {
  test::TmpfsMount ro(dir / "ro", "1m");
  if (!ro.ok()) GTEST_SKIP() << "cannot mount a tmpfs here (" << ro.why() << ")";
  ASSERT_TRUE(ro.remount_read_only());
  for (const auto& args : commands(d("ro/out.glb")))  // animate's --video there (its frames elsewhere)
    expect_refused(args, 1, d("ro/out.glb") + ": cannot write: ",
                   "output folder " + d("ro") + " is not writable (Read-only file system)");
  // animate's frame folder there, missing: refused before any work, as a file's folder is.
  expect_refused(
      {"animate", d("p.json"), d("a.json"), "--frames", "2", "-o", d("ro/frames")}, 1,
      d("ro/frames") + ": cannot write: ", "output folder " + d("ro") + " is not writable (Read-only file system)");
  test::write_text(dir / "exp.json", R"({"guide": "guide.png", "grid": {"strategy.lambda_cre": [0.2]}})");
  const test::CliResult r = test::run_cli({"sweep", d("exp.json"), "-o", d("ro/sweep")});
  test::expect_error(r, 1, d("ro/sweep") + ": cannot write: ", "Read-only file system");
  EXPECT_EQ(r.err.find("internal error"), std::string::npos);
}

}  // namespace
}  // namespace lp
