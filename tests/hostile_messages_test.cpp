// Issue #18, point 10: messages that said the wrong thing. A seed of 2^64 - 1 "must be an integer
// >= 0", 1e-320 was "not a finite number", a symbolic-link loop was "no such file", a shape's
// error did not say which field named it, and a shape that is no glTF had its first byte echoed.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "framework/image/image.h"
#include "framework/image/image_io.h"
#include "tests/support/hostile.h"

namespace lp {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

class HostileMessages : public ::testing::Test {
 protected:
  void SetUp() override {
    write_image(dir / "guide.png", Image(32, 24, 1, 0.5f));
    test::write_text(dir / "c.json",
                     R"({"stop": {"max_iterations": 2, "max_seconds": 0}, "track": {"preview": false}})");
  }
  std::string d(const std::string& name) const { return (dir / name).string(); }
  std::vector<std::string> optimize(std::vector<std::string> extra, const std::string& config = "c.json") const {
    std::vector<std::string> a = {"optimize", d(config), "--guide", d("guide.png"),
                                  "--quiet",  "--force", "-o",      d("r.h5")};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }
  test::TempDir dir;
};

TEST_F(HostileMessages, EverySeedFromZeroToTwoToTheSixtyFourMinusOneIsASeed) {
  const std::string top = "18446744073709551615";
  test::CliResult r = test::run_cli(optimize({"--seed", top}));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  test::write_text(dir / "s.json", R"({"seed": )" + top + R"(, "stop": {"max_iterations": 2, "max_seconds": 0}})");
  r = test::run_cli(optimize({}, "s.json"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  test::expect_error(test::run_cli(optimize({"--seed", "18446744073709551616"})), 2, "--seed",
                     "'18446744073709551616': must be an integer in [0, 18446744073709551615]");
  test::expect_error(test::run_cli(optimize({"--seed", "-1"})), 2, "--seed",
                     "must be an integer in [0, 18446744073709551615]");
  test::write_text(dir / "neg.json", R"({"seed": -1})");
  test::expect_error(test::run_cli(optimize({}, "neg.json")), 2, d("neg.json") + ": /seed = -1",
                     "must be an integer >= 0");
  // Other integers: too large says so, instead of wrapping to a negative number.
  test::write_text(dir / "big.json", R"({"threads": 9223372036854775808})");
  test::expect_error(test::run_cli(optimize({}, "big.json")), 2, d("big.json") + ": /threads = 9223372036854775808",
                     "is too large (at most 9223372036854775807)");
  test::expect_error(test::run_cli(optimize({"--threads", "99999999999999999999"})), 2, "--threads", "is out of range");
}

TEST_F(HostileMessages, ASubnormalNumberIsANumber) {
  const test::CliResult r = test::run_cli(optimize({"--max-seconds", "1e-320", "--max-iterations", "2"}));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  test::expect_error(test::run_cli(optimize({"--max-seconds", "1e999"})), 2, "--max-seconds",
                     "'1e999' is not a finite number");
  test::expect_error(test::run_cli(optimize({"--max-seconds", "soon"})), 2, "--max-seconds", "'soon' is not a number");
}

// A wrong-typed value is quoted in the message, cut to sixty bytes; the cut falls on a
// character, never inside one (a cut emoji was an internal error, exit 1).
TEST_F(HostileMessages, AQuotedValueIsCutBetweenCharacters) {
  const std::string smile = "\xF0\x9F\x98\x80";
  test::write_text(dir / "emoji.json", R"({"seed": ")" + std::string(58, 'e') + smile + R"(tail"})");
  const test::CliResult r = test::run_cli(optimize({}, "emoji.json"));
  test::expect_error(r, 2, d("emoji.json") + ": /seed = \"" + std::string(56, 'e') + "...", "must be an integer");
  EXPECT_THAT(r.err, Not(HasSubstr("\xF0")));
  EXPECT_FALSE(fs::exists(dir / "r.h5"));
}

TEST_F(HostileMessages, ASymbolicLinkLoopIsNotAMissingFile) {
  fs::create_symlink(d("b.json"), d("a.json"));
  fs::create_symlink(d("a.json"), d("b.json"));
  fs::create_symlink(d("b.png"), d("a.png"));
  fs::create_symlink(d("a.png"), d("b.png"));
  const std::string loop = "cannot be read: Too many levels of symbolic links";
  test::expect_error(test::run_cli({"render", d("a.json"), "-o", d("o.png")}), 2, d("a.json") + ": ", loop);
  test::expect_error(test::run_cli(optimize({}, "a.json")), 2, d("a.json") + ": ", loop);
  test::expect_error(test::run_cli({"optimize", d("c.json"), "--guide", d("a.png"), "-o", d("r.h5")}), 2,
                     d("a.png") + ": ", loop);
}

TEST_F(HostileMessages, ShapeErrorsNameTheFieldThatNamedTheShape) {
  test::write_text(dir / "bad.glb", "hello world");
  test::write_text(dir / "p.json",
                   R"({"width": 16, "height": 16, "shapes": ["builtin:circle", "bad.glb"], "instances": []})");
  const std::string glb = ": not a GLB file (the first 4 bytes are not \"glTF\")";
  test::expect_error(test::run_cli({"render", d("p.json"), "-o", d("o.png")}), 2,
                     d("p.json") + ": /shapes/1: " + d("bad.glb"), glb);
  test::expect_error(test::run_cli({"score", d("p.json"), "--guide", d("guide.png"), "--aspect", "stretch"}), 2,
                     d("p.json") + ": /shapes/1: " + d("bad.glb"), glb);
  // A shape the flag named: the flag is blamed, with the field it set.
  test::expect_error(test::run_cli(optimize({"--shapes", d("bad.glb")})), 2, "--shapes: /shapes/0: " + d("bad.glb"),
                     glb);
  test::write_text(dir / "s.json", R"({"shapes": ["builtin:square", "bad.glb"]})");
  test::expect_error(test::run_cli(optimize({}, "s.json")), 2, d("s.json") + ": /shapes/1: " + d("bad.glb"), glb);
}

TEST_F(HostileMessages, AShapeThatIsNoGltfIsNotEchoedBack) {
  test::write_text(dir / "img.gltf", "\x89PNG\r\n\x1a\n\x00\x00\x00\rIHDR");
  test::write_text(dir / "p.json", R"({"width": 16, "height": 16, "shapes": ["img.gltf"], "instances": []})");
  const test::CliResult r = test::run_cli({"render", d("p.json"), "-o", d("o.png")});
  test::expect_error(r, 2, d("p.json") + ": /shapes/0: " + d("img.gltf"),
                     ": not a glTF file (a .gltf holds JSON text starting with '{', a .glb starts with \"glTF\")");
  for (unsigned char c : r.err)
    EXPECT_TRUE(c == '\n' || (c >= 0x20 && c < 0x7f)) << "byte " << int(c) << " in " << r.err;
}

TEST_F(HostileMessages, ASweepFolderThatCannotBeMadeIsOneOutputError) {
  write_image(dir / "g.png", Image(16, 16, 1, 0.5f));
  test::write_text(dir / "exp.json", R"({"guide": "g.png", "grid": {"strategy.lambda_cre": [0.2]}})");
  test::write_text(dir / "file", "x");
  const test::CliResult r = test::run_cli({"sweep", d("exp.json"), "-o", d("file/sweep")});
  test::expect_error(r, 1, d("file/sweep") + ": cannot write: cannot create the sweep folder: ", "Not a directory");
  EXPECT_EQ(r.err.find("internal error"), std::string::npos);
}

}  // namespace
}  // namespace lp
