// Issue #29, item 6: a named FIFO given as an input (a pattern to render or score, the config of
// optimize, animate or export) blocked in open() with no writer, deaf to Ctrl-C. It is refused
// before anything opens it; a shell's <(...) (an anonymous pipe with its writer) still reads.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <chrono>

#include "tests/support/hostile.h"

namespace lp {
namespace {

namespace fs = std::filesystem;

const char* kPattern = R"({"width": 64, "height": 48, "shapes": ["builtin:circle"],
  "instances": [{"x": 16, "y": 16, "scale": 16}]})";

test::CliResult run_bounded(const std::vector<std::string>& args) {
  std::vector<std::string> all = {"-s", "KILL", "20", LIGHTPLAN_BINARY};
  all.insert(all.end(), args.begin(), args.end());
  return test::run_program("/usr/bin/timeout", all);
}

TEST(InputFifo, ANamedPipeIsRefusedBeforeItIsOpened) {
  test::TempDir dir;
  const fs::path fifo = dir / "pf.json";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  test::write_text(dir / "p.json", kPattern);
  const std::string guide = (test::source_dir() / "experiments/assets/strokes.png").string();
  const std::string p = (dir / "p.json").string(), f = fifo.string();
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"render", f, "-o", (dir / "x.svg").string()},
        std::vector<std::string>{"score", f, "--guide", guide},
        std::vector<std::string>{"optimize", f, "--guide", guide, "-o", (dir / "r.h5").string()},
        std::vector<std::string>{"animate", p, f, "--frames", "2", "-o", (dir / "frames").string()},
        std::vector<std::string>{"export", p, f, "-o", (dir / "s.glb").string()}}) {
    SCOPED_TRACE(args[0]);
    const auto t0 = std::chrono::steady_clock::now();
    test::expect_error(run_bounded(args), 2, f + ": is a FIFO (named pipe)", "expected");
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
  }
}

TEST(InputFifo, AShellsProcessSubstitutionStillReads) {
  test::TempDir dir;
  test::write_text(dir / "p.json", kPattern);
  const test::CliResult r =
      test::run_program("/bin/bash", {"-c", "exec \"$0\" render <(cat \"$1\") -o \"$2\"", LIGHTPLAN_BINARY,
                                      (dir / "p.json").string(), (dir / "x.svg").string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(dir / "x.svg"));
}

}  // namespace
}  // namespace lp
