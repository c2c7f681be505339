// Issue #29, item 16: numbers past the range of the parser's integer type are refused, not
// wrapped: `--size 4294967360x4294967344` ran at 64x48 (sscanf's %d wraps at 2^32).
#include <gtest/gtest.h>

#include "tests/support/hostile.h"

namespace lp {
namespace {

namespace fs = std::filesystem;

TEST(HostileNumbers, ASizeBeyondTheIntegerRangeIsRefusedNotWrapped) {
  test::TempDir dir;
  for (const std::string size : {"4294967360x4294967344", "64x4294967344", "4294967360x48",
                                 "99999999999999999999999x48", "-4294967232x48", "64x48x", " 64x48", "+64x48"}) {
    SCOPED_TRACE(size);
    const fs::path run = dir / "r.h5";
    fs::remove(run);  // a wrapped size that ran leaves one
    const test::CliResult r =
        test::run_cli({"optimize", "--guide", (test::source_dir() / "experiments/assets/strokes.png").string(),
                       "--size", size, "--max-iterations", "1", "--quiet", "-o", run.string()});
    test::expect_error(r, 2, "--size: '" + size + "' is not WxH", "[1, 16384]");
    EXPECT_FALSE(fs::exists(run));
  }
}

}  // namespace
}  // namespace lp
