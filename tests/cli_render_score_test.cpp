// `lightplan render` and `lightplan score` as a user runs them: outputs, and bad input getting
// one line, exit code 2 and no output file.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "framework/image/guide.h"
#include "framework/image/image_io.h"
#include "framework/objective/density.h"
#include "framework/objective/mean_abs_difference.h"
#include "framework/pattern/pattern_io.h"
#include "framework/render/shape_loader.h"
#include "tests/support/test_support.h"

namespace lp {
namespace {

using ::testing::HasSubstr;
using ::testing::StartsWith;

const char* kPattern = R"({"width": 64, "height": 48, "shapes": ["builtin:square", "builtin:circle"],
  "instances": [{"x": 16, "y": 16, "scale": 16, "color": [1, 0, 0]},
                {"x": 44, "y": 30, "scale": 20, "shape": 1, "color": [0, 0, 1]}]})";

void expect_input_error(const test::CliResult& r, const std::string& what) {
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, StartsWith("lightplan: error: "));
  EXPECT_THAT(r.err, HasSubstr(what));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

TEST(CliRender, WritesAntialiasedAndBinaryImages) {
  test::TempDir dir;
  test::write_text(dir / "p.json", kPattern);
  auto r = test::run_cli({"render", (dir / "p.json").string(), "-o", (dir / "out.png").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Image img = load_guide_native(dir / "out.png", {GuideChannel::Red, false});
  EXPECT_EQ(img.width, 64);
  EXPECT_FLOAT_EQ(img.at(16, 16), 1.0f);  // inside the red square
  EXPECT_FLOAT_EQ(img.at(44, 30), 0.0f);  // inside the blue circle
  r = test::run_cli({"render", (dir / "p.json").string(), "--binary", "-o", (dir / "mask.png").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Image mask = load_guide_native(dir / "mask.png");
  double covered = 0;
  for (float v : mask.data) covered += v;
  EXPECT_NEAR(covered, 16 * 16 + 3.14159 * 100, 12);
}

TEST(CliRender, RefusesToOverwriteWithoutForce) {
  test::TempDir dir;
  test::write_text(dir / "p.json", kPattern);
  test::write_text(dir / "out.png", "keep me");
  auto r = test::run_cli({"render", (dir / "p.json").string(), "-o", (dir / "out.png").string()});
  expect_input_error(r, "already exists");
  EXPECT_EQ(test::read_text(dir / "out.png"), "keep me");
  r = test::run_cli({"render", (dir / "p.json").string(), "-o", (dir / "out.png").string(), "--force"});
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST(CliRender, BadInputsFailCleanly) {
  test::TempDir dir;
  test::write_text(dir / "p.json", kPattern);
  test::write_text(dir / "bad.json", R"({"width": 64, "height": 48, "shapes": ["builtin:square"],
    "instances": [{"x": 1, "y": 2, "scale": -3}]})");
  const std::string out = (dir / "o.png").string();
  expect_input_error(test::run_cli({"render", (dir / "missing.json").string(), "-o", out}),
                     "missing.json: no such file");
  expect_input_error(test::run_cli({"render", (dir / "bad.json").string(), "-o", out}), "/instances/0/scale = -3");
  expect_input_error(test::run_cli({"render", (dir / "p.json").string(), "-o", (dir / "p.json" / "o.png").string()}),
                     "p.json is not a folder");
  expect_input_error(test::run_cli({"render", (dir / "p.json").string(), "-o", (dir / "o.xyz").string()}), "o.xyz");
  expect_input_error(test::run_cli({"render", (dir / "p.json").string()}), "missing -o");
  expect_input_error(test::run_cli({"render", (dir / "p.json").string(), "-o", out, "--bogus"}),
                     "unknown option --bogus");
  expect_input_error(test::run_cli({"render", (dir / "p.json").string(), "-o", out, "--background", "2,0,0"}),
                     "--background");
  expect_input_error(test::run_cli({"frobnicate"}), "unknown command");
  EXPECT_EQ(test::count_files(dir.path()), 2);  // nothing half-written
}

TEST(CliScore, PrintsZAndJsonMatchingAHandComputedValue) {
  test::TempDir dir;
  // One white 16x16 square on a black 64x48 guide that is white in exactly that square: z = 0.
  test::write_text(dir / "p.json", R"({"width": 64, "height": 48, "shapes": ["builtin:square"],
    "instances": [{"x": 16, "y": 16, "scale": 16}]})");
  Image guide(64, 48, 1, 0.0f);
  for (int y = 8; y < 24; ++y)
    for (int x = 8; x < 24; ++x) guide.at(x, y) = 1.0f;
  guide.at(40, 40) = 1.0f;  // one lit pixel the pattern misses: z = 1 / (64 * 48)
  write_image(dir / "g.png", guide);
  auto r = test::run_cli({"score", (dir / "p.json").string(), "--guide", (dir / "g.png").string(), "--json", "--diff",
                          (dir / "d.png").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("\"pixels\":3072"));
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["z"].get<double>(), 1.0 / 3072, 1e-9);
  EXPECT_TRUE(std::filesystem::exists(dir / "d.png"));
  r = test::run_cli({"score", (dir / "p.json").string(), "--guide", (dir / "g.png").string()});
  EXPECT_THAT(r.out, HasSubstr("z = 0.000326"));
}

// Beside the paper's z, score reports the objective optimize minimises by default (density) or
// the one --objective names, with its reference: the same values the library's objectives give.
TEST(CliScore, ScoresByTheDefaultObjectiveBesideThePapersZ) {
  test::TempDir dir;
  test::write_text(dir / "p.json", kPattern);
  Image grey(64, 48, 1, 0.0f);
  for (int y = 0; y < 48; ++y)
    for (int x = 0; x < 40; ++x) grey.at(x, y) = 0.15f + 0.7f * static_cast<float>(x) / 40.0f;
  write_image(dir / "grey.png", grey);
  const std::string p = (dir / "p.json").string(), g = (dir / "grey.png").string();
  const Pattern pattern = load_pattern(p);
  const ShapeSet shapes = load_shapes(pattern.shapes);
  const Image guide = load_guide(g, 64, 48);
  auto score = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = {"score", p, "--guide", g, "--json"};
    a.insert(a.end(), extra.begin(), extra.end());
    const auto r = test::run_cli(a);
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return nlohmann::json::parse(r.out);
  };
  const double paper = MeanAbsDifference(guide, shapes).evaluate(pattern);
  const auto j = score({});
  EXPECT_EQ(j["z"].get<double>(), paper);
  EXPECT_EQ(j["objective"]["type"], "density");
  const DensityObjective density(guide, shapes, DensityObjective::Options{});
  EXPECT_EQ(j["objective"]["z"].get<double>(), density.evaluate(pattern));
  EXPECT_NE(j["objective"]["z"].get<double>(), paper) << "a grey guide is scored blurred";
  EXPECT_EQ(j["objective"]["reference"]["label"], "z_ht");
  EXPECT_EQ(j["objective"]["reference"]["value"].get<double>(), density.halftone_z());
  EXPECT_FALSE(j["objective"]["reference"]["proven"].get<bool>());

  const auto m = score({"--objective", "mean_abs"});
  EXPECT_EQ(m["objective"]["z"].get<double>(), paper);
  EXPECT_EQ(m["objective"]["reference"]["label"], "z_LB");
  EXPECT_TRUE(m["objective"]["reference"]["proven"].get<bool>());
  const auto b = score({"--objective", R"({"type": "density", "sigma": 1.5, "edges": "blurred"})"});
  EXPECT_EQ(
      b["objective"]["z"].get<double>(),
      DensityObjective(guide, shapes, {.sigma = 1.5, .edges = DensityObjective::Edges::Blurred}).evaluate(pattern));

  const auto text = test::run_cli({"score", p, "--guide", g});
  EXPECT_THAT(text.out, HasSubstr("\ndensity z = "));
  EXPECT_THAT(text.out, HasSubstr(" z_ht), z_ht = "));
  EXPECT_THAT(text.out, HasSubstr("(reached, not a bound)"));
}

TEST(CliScore, ABadObjectiveNamesTheFlagAndWritesNothing) {
  test::TempDir dir;
  test::write_text(dir / "p.json", kPattern);
  write_image(dir / "g.png", Image(64, 48, 1, 0.5f));
  const std::string p = (dir / "p.json").string(), g = (dir / "g.png").string(), d = (dir / "d.png").string();
  for (const auto& [value, what] : std::vector<std::pair<std::string, std::string>>{
           {"nope", "--objective: /type = \"nope\": unknown objective"},
           {R"({"type": "density", "sigma": -1})", "--objective: /sigma = -1"},
           {R"({"type": "density", "blur": 2})", "--objective: /blur: unknown key"},
           {"{broken", "--objective: malformed JSON"},
           {R"({"type": "density", "sigma": 40})", "sigma"},  // wider than a third of the frame
           {"in_motion", "--objective: in_motion scores the pattern in a run's motion"}}) {
    expect_input_error(test::run_cli({"score", p, "--guide", g, "--objective", value, "--diff", d}), what);
    EXPECT_FALSE(std::filesystem::exists(d)) << value;
  }
}

TEST(CliScore, BadGuideAndOptionsFailCleanly) {
  test::TempDir dir;
  test::write_text(dir / "p.json", kPattern);
  test::write_text(dir / "broken.png", "\x89PNG\r\n\x1a\n not really");
  const std::string p = (dir / "p.json").string();
  expect_input_error(test::run_cli({"score", p}), "missing --guide");
  expect_input_error(test::run_cli({"score", p, "--guide", (dir / "none.png").string()}), "none.png");
  expect_input_error(test::run_cli({"score", p, "--guide", (dir / "broken.png").string()}), "broken.png");
  expect_input_error(test::run_cli({"score", p, "--guide", (dir / "broken.png").string(), "--channel", "purple"}),
                     "purple");
  expect_input_error(test::run_cli({"score", p, "--guide", (dir / "broken.png").string(), "--cell-size", "0"}),
                     "--cell-size");
}

TEST(Cli, HelpDescribesEveryCommand) {
  auto r = test::run_cli({"--help"});
  EXPECT_EQ(r.exit_code, 0);
  for (const char* cmd : {"render", "score"}) {
    EXPECT_THAT(r.out, HasSubstr(cmd));
    auto h = test::run_cli({cmd, "--help"});
    EXPECT_EQ(h.exit_code, 0);
    EXPECT_THAT(h.out, HasSubstr("usage: lightplan " + std::string(cmd)));
  }
}

}  // namespace
}  // namespace lp
