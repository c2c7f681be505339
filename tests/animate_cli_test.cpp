// `lightplan animate` as an artist runs it: bad input is one line and exit code 2 with nothing
// written; a small run writes frames, an MP4 and animation.h5; Ctrl-C still closes the video.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <thread>

#include <H5Cpp.h>

#include "framework/pattern/pattern_io.h"
#include "framework/post/video_writer.h"
#include "framework/track/run_metadata.h"
#include "tests/support/random_pattern.h"
#include "tests/support/test_support.h"

extern char** environ;

namespace lp {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

class AnimCli : public ::testing::Test {
 protected:
  void SetUp() override {
    save_pattern(dir / "p.json", test::random_pattern(64, 48, 12, 6, 14, 3));
    std::string pgm = "P5 64 48 255\n";
    for (int y = 0; y < 48; ++y)
      for (int x = 0; x < 64; ++x) pgm += static_cast<char>((x - 32) * (x - 32) + (y - 24) * (y - 24) < 300 ? 255 : 0);
    test::write_text(dir / "guide.pgm", pgm);
  }
  fs::path config(const std::string& animation, const std::string& frames) {
    const fs::path p = dir / "c.json";
    test::write_text(p, R"({"seed": 3, "guide": {"path": "guide.pgm"}, "animation": )" + animation + R"(, "frames": )" +
                            frames + "}");
    return p;
  }
  // One line on stderr naming `what`, exit code 2, and `out` not created.
  void expect_bad(const test::CliResult& r, const std::string& what, const fs::path& out) {
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_THAT(r.err, StartsWith("lightplan: error: "));
    EXPECT_THAT(r.err, HasSubstr(what));
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_FALSE(fs::exists(out)) << "something was written";
  }
  test::TempDir dir;
};

TEST_F(AnimCli, NonPositiveFrameCount) {
  const auto c = config("{}", "{}");
  for (const char* n : {"0", "-3"})
    expect_bad(
        test::run_cli({"animate", (dir / "p.json").string(), c.string(), "--frames", n, "-o", (dir / "out").string()}),
        "--frames", dir / "out");
}

TEST_F(AnimCli, BadMotionValuesNameTheField) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"({"fps": 0})", "/animation/fps"},
      {R"({"fps": -30})", "/animation/fps"},
      {R"({"instance": {"frequency": 0}})", "/animation/instance/frequency"},
      {R"({"group": {"damping": 1}})", "/animation/group/damping"},
      {R"({"group": {"damping": 0}})", "/animation/group/damping"},
      {R"({"group": {"range": -1}})", "/animation/group/range"},
      {R"({"instance": {"offset_range": -0.5}})", "/animation/instance/offset_range"},
      {R"({"instance": {"rotation_range": [1, 2, -3]}})", "/animation/instance/rotation_range"},
  };
  for (const auto& [block, field] : cases) {
    const auto c = config(block, "{}");
    expect_bad(test::run_cli(
                   {"animate", (dir / "p.json").string(), c.string(), "--frames", "3", "-o", (dir / "out").string()}),
               "c.json: " + field, dir / "out");
  }
}

TEST_F(AnimCli, PaletteEntryThatIsNotAColour) {
  const auto c = config("{}", R"({"palette": ["#ffcc00", "orange"]})");
  expect_bad(
      test::run_cli({"animate", (dir / "p.json").string(), c.string(), "--frames", "3", "-o", (dir / "out").string()}),
      "/frames/palette/1", dir / "out");
}

TEST_F(AnimCli, OutputFolderThatIsNotWritable) {
  const auto c = config("{}", "{}");
  test::write_text(dir / "file", "x");
  // Under a regular file (bad input, exit 2), and on a file system no one can create files in,
  // root included (an output error, exit 1, as for every command's output folder).
  for (const auto& [out, code] :
       {std::pair{dir / "file" / "out", 2}, std::pair{fs::path("/proc/lightplan-test-out"), 1}}) {
    const auto r =
        test::run_cli({"animate", (dir / "p.json").string(), c.string(), "--frames", "3", "-o", out.string()});
    EXPECT_EQ(r.exit_code, code) << r.err;
    EXPECT_THAT(r.err, HasSubstr(out.string()));
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  EXPECT_EQ(test::count_files(dir.path()), 4);  // p.json, guide.pgm, c.json, file
}

TEST_F(AnimCli, NoFfmpegOnPathWhenVideoIsAsked) {
  const auto c = config("{}", "{}");
  const auto r = test::run_cli_env({"animate", (dir / "p.json").string(), c.string(), "--frames", "3", "-o",
                                    (dir / "out").string(), "--video", (dir / "v.mp4").string()},
                                   {"PATH=" + (dir / "empty-bin").string()});
  expect_bad(r, "ffmpeg", dir / "out");
  EXPECT_FALSE(fs::exists(dir / "v.mp4"));
}

// A run file laid out as docs/run-file-format.md describes (what `lightplan optimize` writes).
void write_run_file(const fs::path& path, const Pattern& p, const std::string& guide, bool with_rows) {
  struct Row {
    double x, y, scale, rotation[3];
    std::int32_t shape;
    float color[3];
  };
  const hsize_t three = 3;
  H5::CompType t(sizeof(Row));
  t.insertMember("x", HOFFSET(Row, x), H5::PredType::NATIVE_DOUBLE);
  t.insertMember("y", HOFFSET(Row, y), H5::PredType::NATIVE_DOUBLE);
  t.insertMember("scale", HOFFSET(Row, scale), H5::PredType::NATIVE_DOUBLE);
  t.insertMember("rotation", HOFFSET(Row, rotation), H5::ArrayType(H5::PredType::NATIVE_DOUBLE, 1, &three));
  t.insertMember("shape", HOFFSET(Row, shape), H5::PredType::NATIVE_INT32);
  t.insertMember("color", HOFFSET(Row, color), H5::ArrayType(H5::PredType::NATIVE_FLOAT, 1, &three));
  std::vector<Row> rows;
  for (const auto& i : p.instances)
    rows.push_back({i.x,
                    i.y,
                    i.scale,
                    {i.rotation[0], i.rotation[1], i.rotation[2]},
                    i.shape,
                    {i.color[0], i.color[1], i.color[2]}});
  if (!with_rows) rows.clear();
  H5::H5File f(path.string(), H5F_ACC_TRUNC);
  auto str = [](H5::H5Object& o, const char* name, const std::string& v) {
    H5::StrType st(H5::PredType::C_S1, H5T_VARIABLE);
    st.setCset(H5T_CSET_UTF8);  // as the optimizer (and h5py) write them
    const char* c = v.c_str();
    o.createAttribute(name, st, H5::DataSpace(H5S_SCALAR)).write(st, &c);
  };
  auto i64 = [](H5::H5Object& o, const char* name, std::int64_t v) {
    o.createAttribute(name, H5::PredType::NATIVE_INT64, H5::DataSpace(H5S_SCALAR))
        .write(H5::PredType::NATIVE_INT64, &v);
  };
  str(f, "schema", "lightplan-run");
  i64(f, "schema_version", 1);
  str(f, "status", with_rows ? "done" : "running");
  str(f, "guide_path", guide);
  H5::Group g = f.createGroup("/pattern");
  i64(g, "width", p.width);
  i64(g, "height", p.height);
  str(g, "shapes", Json(p.shapes).dump());
  const hsize_t n = rows.size();
  H5::DataSet d = g.createDataSet("final", t, H5::DataSpace(1, &n));
  if (n) d.write(rows.data(), t);
}

TEST_F(AnimCli, AnimatesARunFileIntoTwoFoldersAndLeavesTheRunUntouched) {
  const Pattern p = load_pattern(dir / "p.json");
  write_run_file(dir / "run.h5", p, (dir / "guide.pgm").string(), true);
  test::write_text(dir / "c.json", R"({"seed": 2})");  // the guide comes from the run
  const std::string sha_before = file_sha1(dir / "run.h5");
  const auto mtime_before = fs::last_write_time(dir / "run.h5");
  ASSERT_FALSE(sha_before.empty());
  // Two animations of one run (the usual way to try another look) need no --force: each record
  // is in its own folder.
  for (const char* out : {"out", "out2"}) {
    const auto r = test::run_cli(
        {"animate", (dir / "run.h5").string(), (dir / "c.json").string(), "--frames", "3", "-o", (dir / out).string()});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_TRUE(fs::exists(dir / out / "frame.0003.png"));
    H5::H5File h5((dir / out / "animation.h5").string(), H5F_ACC_RDONLY);
    hsize_t n = 0;
    h5.openDataSet("/animation/z_frame").getSpace().getSimpleExtentDims(&n);
    EXPECT_EQ(n, 3u);
    EXPECT_THAT(r.out, Not(HasSubstr("run.h5 ")));
  }
  const auto exported = test::run_cli({"export", (dir / "run.h5").string(), (dir / "c.json").string(), "--frames", "3",
                                       "-o", (dir / "s.glb").string()});
  ASSERT_EQ(exported.exit_code, 0) << exported.err;
  EXPECT_EQ(file_sha1(dir / "run.h5"), sha_before);
  EXPECT_EQ(fs::last_write_time(dir / "run.h5"), mtime_before);
  H5::H5File run((dir / "run.h5").string(), H5F_ACC_RDONLY);
  EXPECT_FALSE(run.nameExists("/animation"));
}

TEST_F(AnimCli, RunFileWithoutAFinalPatternOrNotHdf5) {
  const auto c = config("{}", "{}");
  write_run_file(dir / "running.h5", load_pattern(dir / "p.json"), "", false);
  expect_bad(test::run_cli(
                 {"animate", (dir / "running.h5").string(), c.string(), "--frames", "3", "-o", (dir / "out").string()}),
             "/pattern/final: is empty", dir / "out");
  test::write_text(dir / "fake.h5", "not hdf5");
  expect_bad(
      test::run_cli({"animate", (dir / "fake.h5").string(), c.string(), "--frames", "3", "-o", (dir / "out").string()}),
      "is not an HDF5 file", dir / "out");
}

TEST_F(AnimCli, WritesFramesVideoAndFidelity) {
  if (find_program("ffmpeg").empty()) GTEST_SKIP() << "no ffmpeg on PATH";
  // Not looping, so frame 0 is the unmoved pattern.
  const auto c = config(R"({"fps": 24, "loop": false})",
                        R"({"color_range": ["#ff8800", "#ffee99"], "start_number": 10, "preset": "ultrafast"})");
  const auto r = test::run_cli({"animate", (dir / "p.json").string(), c.string(), "--frames", "5", "-o",
                                (dir / "out").string(), "--video", (dir / "out" / "v.mp4").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (int n = 10; n < 15; ++n) EXPECT_TRUE(fs::exists(dir / "out" / ("frame.00" + std::to_string(n) + ".png"))) << n;
  EXPECT_FALSE(fs::exists(dir / "out" / "frame.0015.png"));
  ASSERT_TRUE(fs::exists(dir / "out" / "v.mp4"));
  EXPECT_GT(fs::file_size(dir / "out" / "v.mp4"), 0u);
  EXPECT_THAT(r.out, HasSubstr("ffmpeg -framerate 24 -start_number 10 -i "));
  EXPECT_EQ(test::count_files(dir / "out"), 7);  // five frames, the video, animation.h5: no temporaries

  H5::H5File h5((dir / "out" / "animation.h5").string(), H5F_ACC_RDONLY);
  H5::DataSet z = h5.openDataSet("/animation/z_frame");
  hsize_t n = 0;
  z.getSpace().getSimpleExtentDims(&n);
  EXPECT_EQ(n, 5u);
  std::vector<double> zs(n);
  z.read(zs.data(), H5::PredType::NATIVE_DOUBLE);
  double z_static = -1;
  h5.openGroup("/animation").openAttribute("z_static").read(H5::PredType::NATIVE_DOUBLE, &z_static);
  EXPECT_DOUBLE_EQ(zs[0], z_static);  // frame 0 is the unmoved pattern
  for (double v : zs) EXPECT_TRUE(v >= 0.0 && v <= 1.0);

  if (!find_program("ffprobe").empty()) {
    const auto probe = dir / "probe.txt";
    const std::string cmd =
        "ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames,pix_fmt,codec_name "
        "-of default=nw=1 '" +
        (dir / "out" / "v.mp4").string() + "' > '" + probe.string() + "'";
    ASSERT_EQ(std::system(cmd.c_str()), 0);
    const std::string info = test::read_text(probe);
    EXPECT_THAT(info, HasSubstr("codec_name=h264"));
    EXPECT_THAT(info, HasSubstr("pix_fmt=yuv420p"));
    EXPECT_THAT(info, HasSubstr("nb_read_frames=5"));
  }
}

TEST_F(AnimCli, FailingFfmpegIsAnErrorAndLeavesNoVideo) {
  const auto c = config("{}", "{}");
  const auto r =
      test::run_cli({"animate", (dir / "p.json").string(), c.string(), "--frames", "40", "-o", (dir / "out").string(),
                     "--video", (dir / "v.mp4").string(), "--ffmpeg", "/bin/false", "--no-sequence"});
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_THAT(r.err, HasSubstr("ffmpeg"));
  EXPECT_FALSE(fs::exists(dir / "v.mp4"));
  for (const auto& e : fs::directory_iterator(dir.path()))
    EXPECT_EQ(e.path().string().find(".tmp-"), std::string::npos) << e.path();
}

TEST_F(AnimCli, InterruptFinishesTheCurrentFrameAndClosesTheVideo) {
  if (find_program("ffmpeg").empty()) GTEST_SKIP() << "no ffmpeg on PATH";
  const auto c = config(R"({"loop": false})", R"({"preset": "ultrafast"})");  // 1e8 frames: too long to loop
  const std::string binary = LIGHTPLAN_BINARY;
  std::vector<std::string> args = {
      binary,      "animate", (dir / "p.json").string(), c.string(), "--frames",
      "100000000", "-o",      (dir / "out").string(),    "--video",  (dir / "v.mp4").string()};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string log = (dir / "log.txt").string();
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_addopen(&fa, 2, "/dev/null", O_WRONLY, 0);
  pid_t pid = -1;
  ASSERT_EQ(posix_spawn(&pid, binary.c_str(), &fa, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&fa);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!fs::exists(dir / "out" / "frame.0020.png") && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ::kill(pid, SIGINT);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  EXPECT_THAT(test::read_text(log), HasSubstr("stopped after"));
  ASSERT_TRUE(fs::exists(dir / "v.mp4"));
  EXPECT_GT(fs::file_size(dir / "v.mp4"), 0u);
  EXPECT_TRUE(fs::exists(dir / "out" / "animation.h5"));
}

}  // namespace
}  // namespace lp

namespace lp {
namespace {

TEST_F(AnimCli, ExportKeysTheSameMotion) {
  const auto c = config(R"({"fps": 24})", "{}");
  const auto r =
      test::run_cli({"export", (dir / "p.json").string(), c.string(), "--frames", "4", "-o", (dir / "s.glb").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("4 frames at 24 fps"));
  const auto bad = test::run_cli({"export", (dir / "p.json").string(), c.string(), "--frames", "4", "--fps", "30", "-o",
                                  (dir / "t.glb").string()});
  EXPECT_EQ(bad.exit_code, 2);
  EXPECT_THAT(bad.err, HasSubstr("/animation/fps"));
}

}  // namespace
}  // namespace lp
