// The command-line habits of issue 16: a config is optional, `help CMD`, errors from flags name
// the flag, the bash completion and man pages come from the commands' own options.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include "tests/support/image_fixtures.h"
#include "tests/support/test_support.h"

namespace lp {
namespace {

namespace fs = std::filesystem;

struct CliHabits : ::testing::Test {
  test::TempDir dir;
  fs::path guide = dir / "guide.png";
  void SetUp() override {
    std::vector<float> grey(48 * 32);
    for (std::size_t i = 0; i < grey.size(); ++i) grey[i] = (i % 48) < 24 ? 0.9f : 0.1f;
    test::write_pixels(guide, 48, 32, 1, grey);
  }
  // Exit 2, exactly one line, which is `line` ("lightplan: error: " + what) or starts with it.
  static void expect_one_line(const test::CliResult& r, const std::string& start) {
    EXPECT_EQ(r.exit_code, 2) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.rfind("lightplan: error: " + start, 0), 0u) << r.err;
  }
};

TEST_F(CliHabits, HelpCommandIsTheCommandsHelp) {
  const test::CliResult a = test::run_cli({"help", "optimize"}), b = test::run_cli({"optimize", "--help"});
  EXPECT_EQ(a.exit_code, 0);
  EXPECT_EQ(a.out, b.out);
  EXPECT_NE(a.out.find("usage: lightplan optimize [CONFIG.json]"), std::string::npos) << a.out;
  const test::CliResult bad = test::run_cli({"help", "optimise"});
  expect_one_line(bad, "help: unknown command 'optimise'");
}

TEST_F(CliHabits, OptimizeAndAnimateRunWithoutAConfig) {
  const fs::path run = dir / "run.h5";
  const test::CliResult o = test::run_cli({"optimize", "--guide", guide.string(), "--shapes", "builtin:circle",
                                           "--max-iterations", "20", "--quiet", "-o", run.string()});
  ASSERT_EQ(o.exit_code, 0) << o.err;
  EXPECT_TRUE(fs::exists(run));
  EXPECT_TRUE(fs::exists(dir / "run.pattern.json"));
  const test::CliResult a = test::run_cli({"animate", run.string(), "--frames", "2", "-o", (dir / "frames").string()});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  EXPECT_TRUE(fs::exists(dir / "frames" / "frame.0001.png")) << a.out;
  // An error about the defaults names the command, since there is no file to name.
  const test::CliResult none = test::run_cli({"optimize", "--quiet", "-o", (dir / "r2.h5").string()});
  expect_one_line(none, "optimize: /guide: no guide image");
}

TEST_F(CliHabits, AnErrorFromAFlagNamesTheFlag) {
  const std::string out = (dir / "r.h5").string();
  const std::vector<std::string> base = {"optimize", "--guide", guide.string(), "--quiet", "-o", out};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = base;
    a.insert(a.end(), extra.begin(), extra.end());
    return test::run_cli(a);
  };
  expect_one_line(with({"--shapes", "builtin:circle", "builtin:hexagon"}),
                  "--shapes: /shapes/1: unknown built-in shape 'builtin:hexagon'");
  expect_one_line(with({"--set", "strategy.lamda_cre=0.2"}),
                  "--set strategy.lamda_cre=0.2: /strategy/lamda_cre: unknown key");
  expect_one_line(with({"--set", "track.candidates_every=0"}),
                  "--set track.candidates_every=0: /track/candidates_every = 0: must be an integer in [1, ");
  expect_one_line(with({"--strategy", "genetic"}), "--strategy: /strategy/type = \"genetic\": unknown strategy");
  // The config's own field is still the config's.
  const fs::path config = dir / "c.json";
  test::write_text(config, R"({"strategy": {"lamda_cre": 0.2}})");
  expect_one_line(test::run_cli({"optimize", config.string(), "--guide", guide.string(), "-o", out}),
                  config.string() + ": /strategy/lamda_cre: unknown key");
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(CliHabits, EveryCommandMakesAMissingOutputFolderTheSameWay) {
  const fs::path run = dir / "a" / "b" / "run.h5";
  ASSERT_EQ(
      test::run_cli({"optimize", "--guide", guide.string(), "--max-iterations", "5", "--quiet", "-o", run.string()})
          .exit_code,
      0);
  EXPECT_TRUE(fs::exists(run));
  EXPECT_TRUE(fs::exists(dir / "a" / "b" / "run.pattern.json"));
  const std::string pattern = (dir / "a" / "b" / "run.pattern.json").string();
  EXPECT_EQ(test::run_cli({"render", pattern, "-o", (dir / "r" / "x" / "out.png").string()}).exit_code, 0);
  EXPECT_TRUE(fs::exists(dir / "r" / "x" / "out.png"));
  EXPECT_EQ(test::run_cli({"render", pattern, "-o", (dir / "s" / "out.svg").string()}).exit_code, 0);
  EXPECT_TRUE(fs::exists(dir / "s" / "out.svg"));
  EXPECT_EQ(test::run_cli({"score", pattern, "--guide", guide.string(), "--diff", (dir / "d" / "diff.png").string()})
                .exit_code,
            0);
  EXPECT_TRUE(fs::exists(dir / "d" / "diff.png"));
  const test::CliResult e = test::run_cli(
      {"export", pattern, "-o", (dir / "e" / "scene.glb").string(), "--points", (dir / "p" / "q" / "pts").string()});
  EXPECT_EQ(e.exit_code, 0) << e.err;
  EXPECT_TRUE(fs::exists(dir / "e" / "scene.glb"));
  EXPECT_TRUE(fs::exists(dir / "p" / "q" / "pts.0001.csv"));
  EXPECT_EQ(test::run_cli({"animate", run.string(), "--frames", "1", "-o", (dir / "f" / "g").string()}).exit_code, 0);
  EXPECT_TRUE(fs::exists(dir / "f" / "g" / "frame.0001.png"));
  // Bad input makes no folder: the folders are made after every input has been checked.
  EXPECT_EQ(
      test::run_cli({"render", pattern, "--background", "9,9,9", "-o", (dir / "no" / "x.png").string()}).exit_code, 2);
  EXPECT_EQ(test::run_cli({"optimize", "--guide", (dir / "none.png").string(), "-o", (dir / "no" / "r.h5").string()})
                .exit_code,
            2);
  EXPECT_FALSE(fs::exists(dir / "no"));
}

TEST_F(CliHabits, TheBashCompletionCompletesCommandsOptionsAndConfigKeys) {
  const test::CliResult script = test::run_cli({"completion"});
  ASSERT_EQ(script.exit_code, 0) << script.err;
  const fs::path file = dir / "lightplan.bash";
  test::write_text(file, script.out);
  // The script run by bash itself, as the shell calls it: COMP_WORDS and COMP_CWORD in, COMPREPLY out.
  auto complete = [&](const std::string& words, int cword) {
    const std::string bash = test::find_on_path("bash");
    const test::CliResult r = test::run_program(
        bash, {"-c", "source '" + file.string() + "'; COMP_WORDS=(" + words + "); COMP_CWORD=" + std::to_string(cword) +
                         "; _lightplan; printf '%s\\n' \"${COMPREPLY[@]}\""});
    EXPECT_EQ(r.exit_code, 0) << r.err;
    return r.out;
  };
  EXPECT_EQ(complete("lightplan opt", 1), "optimize\noptions\n");
  EXPECT_EQ(complete("lightplan optimize --gu", 2), "--guide\n");
  EXPECT_EQ(complete("lightplan animate --vid", 2), "--video\n");
  EXPECT_EQ(complete("lightplan optimize --set track.candidates_e", 3), "track.candidates_every=\n");
  EXPECT_EQ(complete("lightplan optimize --strategy local", 3), "local_search\n");
  EXPECT_EQ(complete("lightplan help stu", 2), "studio\n");
  const test::CliResult bad = test::run_cli({"completion", "fish"});
  expect_one_line(bad, "completion: 'fish': only bash is supported");
}

TEST_F(CliHabits, ManPagesAreMadeFromEachCommandsHelp) {
  const fs::path man = fs::path(LIGHTPLAN_BINARY).parent_path() / "generated_docs" / "man1";
  if (test::find_on_path("help2man").empty()) GTEST_SKIP() << "help2man is not installed";
  ASSERT_TRUE(fs::exists(man / "lightplan.1")) << man;
  for (const char* command : {"optimize", "animate", "export", "studio", "sweep"}) {
    const std::string page = test::read_text(man / ("lightplan-" + std::string(command) + ".1"));
    EXPECT_NE(page.find(".TH LIGHTPLAN-"), std::string::npos) << command;
    EXPECT_NE(page.find("usage: lightplan " + std::string(command)), std::string::npos) << command;  // its --help
  }
}

}  // namespace
}  // namespace lp
