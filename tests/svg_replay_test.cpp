// The vector and preview outputs (issue 16, item 5): `render -o x.svg` writes one path per
// instance whose area is the raster's coverage; `replay` turns a run's snapshots into a video.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sstream>

#include "framework/objective/mean_abs_difference.h"
#include "framework/pattern/pattern_io.h"
#include "framework/render/raster.h"
#include "tests/support/gltf_builder.h"
#include "tests/support/random_pattern.h"
#include "tests/support/test_support.h"

namespace lp {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

using Loop = std::vector<Eigen::Vector2d>;

// The d attributes of every <path>, each parsed into its M ... L ... Z loops.
std::vector<std::vector<Loop>> parse_paths(const std::string& svg) {
  std::vector<std::vector<Loop>> out;
  for (std::size_t at = svg.find("<path"); at != std::string::npos; at = svg.find("<path", at + 1)) {
    const std::size_t d = svg.find(" d=\"", at) + 4, end = svg.find('"', d);
    std::stringstream ss(svg.substr(d, end - d));
    std::vector<Loop> loops;
    std::string tok;
    while (ss >> tok) {
      if (tok[0] == 'M') loops.emplace_back();
      if (tok[0] == 'Z') continue;
      const double x = std::stod(tok.substr(1));
      double y = 0;
      ss >> y;
      loops.back().emplace_back(x, y);
    }
    out.push_back(std::move(loops));
  }
  return out;
}

// Even-odd inside test of one path (all its loops).
bool inside(const std::vector<Loop>& path, double x, double y) {
  bool in = false;
  for (const Loop& l : path)
    for (std::size_t i = 0, j = l.size() - 1; i < l.size(); j = i++)
      if ((l[i].y() > y) != (l[j].y() > y) &&
          x < (l[j].x() - l[i].x()) * (y - l[i].y()) / (l[j].y() - l[i].y()) + l[i].x())
        in = !in;
  return in;
}

TEST(Svg, OnePathPerInstanceCoveringWhatTheRasterCovers) {
  test::TempDir dir;
  const Pattern p = test::random_pattern(240, 180, 45, 8, 40, 31);  // tilted about x and y too
  save_pattern(dir / "p.json", p);
  const auto r = test::run_cli({"render", (dir / "p.json").string(), "-o", (dir / "p.svg").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string svg = test::read_text(dir / "p.svg");
  EXPECT_THAT(svg, HasSubstr("width=\"240\" height=\"180\" viewBox=\"0 0 240 180\""));
  const auto paths = parse_paths(svg);
  ASSERT_EQ(paths.size(), p.instances.size());
  // The union of the paths, sampled at pixel centres as the rasterizer samples, against its mask.
  RasterScratch scratch;
  const auto mask = render_mask(p, test::builtin_shapes(), scratch);
  std::size_t raster = 0, vector = 0, differ = 0;
  for (int y = 0; y < p.height; ++y)
    for (int x = 0; x < p.width; ++x) {
      bool in = false;
      for (const auto& path : paths) in = in || inside(path, x + 0.5, y + 0.5);
      const bool r_in = mask[static_cast<std::size_t>(y) * p.width + x] != 0;
      raster += r_in;
      vector += in;
      differ += in != r_in;
    }
  ASSERT_GT(raster, 1000u);
  EXPECT_NEAR(static_cast<double>(vector), static_cast<double>(raster), 0.01 * raster);
  EXPECT_LT(differ, raster / 100);  // the same pixels, not only as many
}

TEST(Svg, AShapeThatIsNotFlatIsRefusedNamingIt) {
  test::TempDir dir;
  // A tetrahedron: no outline describes its silhouette.
  test::GltfBuilder b;
  const int pos = b.add_positions({0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1});
  const int idx = b.add_indices_u16({0, 1, 2, 0, 1, 3, 0, 2, 3, 1, 2, 3});
  b.add_scene({b.add_node(b.add_mesh(pos, idx))});
  b.write_gltf_embedded(dir.path(), "tetra");
  test::write_text(dir / "p.json", R"({"width": 64, "height": 64, "shapes": ["builtin:square", "tetra.gltf"],
    "instances": [{"x": 20, "y": 20, "scale": 10}, {"x": 40, "y": 40, "scale": 20, "shape": 1, "rotation": [30, 20, 0]}]})");
  const auto r = test::run_cli({"render", (dir / "p.json").string(), "-o", (dir / "p.svg").string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, StartsWith("lightplan: error: "));
  EXPECT_THAT(r.err, HasSubstr("p.json: /shapes/1 = "));
  EXPECT_THAT(r.err, HasSubstr("is not a flat shape"));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(dir / "p.svg"));
  // The same pattern still renders as an image.
  EXPECT_EQ(test::run_cli({"render", (dir / "p.json").string(), "-o", (dir / "p.png").string()}).exit_code, 0);
}

class Replay : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string pgm = "P5 48 32 255\n";
    for (int y = 0; y < 32; ++y)
      for (int x = 0; x < 48; ++x) pgm += static_cast<char>((x - 24) * (x - 24) + (y - 16) * (y - 16) < 120 ? 255 : 0);
    test::write_text(dir / "g.pgm", pgm);
  }
  test::CliResult optimize(const std::string& track) {
    test::write_text(
        dir / "c.json",
        R"({"guide": "g.pgm", "shapes": ["builtin:circle"], "stop": {"max_iterations": 40, "max_seconds": 0},
                                        "track": )" +
            track + "}");
    return test::run_cli(
        {"optimize", (dir / "c.json").string(), "--quiet", "--force", "-o", (dir / "run.h5").string()});
  }
  test::TempDir dir;
};

TEST_F(Replay, WritesOneFramePerSnapshotAndTheHeldFinalAsMp4AndGif) {
  if (test::find_on_path("ffmpeg").empty() || test::find_on_path("ffprobe").empty()) GTEST_SKIP() << "no ffmpeg";
  ASSERT_EQ(optimize(R"({"pattern_every": 1, "preview": false})").exit_code, 0);
  for (const char* name : {"c.mp4", "c.gif"}) {
    const auto r = test::run_cli(
        {"replay", (dir / "run.h5").string(), "-o", (dir / name).string(), "--fps", "10", "--hold", "0.5"});
    ASSERT_EQ(r.exit_code, 0) << r.err;
    std::size_t snapshots = 0;
    ASSERT_EQ(std::sscanf(r.out.c_str(), "wrote %*s (%zu snapshots", &snapshots), 1) << r.out;
    EXPECT_GT(snapshots, 1u);
    const auto probe = test::run_program(
        test::find_on_path("ffprobe"),
        {"-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
         "stream=nb_read_frames,codec_name,width,height", "-of", "default=nw=1", (dir / name).string()});
    ASSERT_EQ(probe.exit_code, 0) << probe.err;
    EXPECT_THAT(probe.out, HasSubstr("nb_read_frames=" + std::to_string(snapshots + 5)));  // + 0.5 s at 10 fps
    EXPECT_THAT(probe.out, HasSubstr(std::string(name) == "c.gif" ? "codec_name=gif" : "codec_name=h264"));
    EXPECT_THAT(probe.out, HasSubstr("width=48"));
  }
}

TEST_F(Replay, BadInputsAreOneLineAndWriteNothing) {
  ASSERT_EQ(optimize(R"({"pattern_every": 0, "preview": false})").exit_code, 0);
  auto refused = [&](const std::vector<std::string>& a, const std::string& what) {
    const auto r = test::run_cli(a);
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_THAT(r.err, HasSubstr(what));
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  };
  const std::string run = (dir / "run.h5").string(), out = (dir / "v.mp4").string();
  refused({"replay", run, "-o", out}, "run.h5: /references: no snapshots to replay");
  refused({"replay", run, "-o", (dir / "v.avi").string()}, "unknown video format '.avi' (expected .mp4 or .gif)");
  refused({"replay", run, "-o", out, "--layer", "far"}, "--layer far: this run has no layers");
  refused({"replay", (dir / "c.json").string(), "-o", out}, "is not an HDF5 file");
  refused({"replay", run, "-o", out, "--fps", "0"}, "--fps");
  refused({"replay", run}, "missing -o");
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(fs::exists(dir / "v.avi"));
}

}  // namespace
}  // namespace lp
