// Issue #29, item 17: raw ESC and BEL bytes from a command name, a file name or a run file's
// attributes reached stderr (a terminal's title set, its screen cleared). Every message shows
// control characters as \xNN, on its one line.
#include <gtest/gtest.h>

#include "framework/core/error.h"
#include "tests/support/hostile.h"

namespace lp {
namespace {

bool has_control(const std::string& s) {
  for (std::size_t i = 0; i + 1 < s.size(); ++i)  // the final newline is the line's own
    if (static_cast<unsigned char>(s[i]) < 0x20 || s[i] == 0x7f) return true;
  return false;
}

TEST(HostileEscapes, ControlCharactersInMessagesAreEscaped) {
  EXPECT_EQ(printable("a\x1b]0;t\x07z\n\x7f"), "a\\x1b]0;t\\x07z\\x0a\\x7f");
  EXPECT_EQ(printable("\xc2\x9b"
                      "2J caf\xc3\xa9"),
            "\\xc2\\x9b2J caf\xc3\xa9");  // C1 CSI escaped, UTF-8 kept
  test::TempDir dir;
  const std::string name = (dir / "a\x1b[2Jb\x07.json").string();
  for (const auto& [args, shown] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"bad\x1b]0;pwned\x07"}, "unknown command 'bad\\x1b]0;pwned\\x07'"},
           {{"help", "x\x1b[2J"}, "unknown command 'x\\x1b[2J'"},
           {{"render", name, "-o", (dir / "x.svg").string()}, "a\\x1b[2Jb\\x07.json: no such file"}}) {
    SCOPED_TRACE(args[0]);
    const test::CliResult r = test::run_cli(args);
    test::expect_error(r, 2, "", shown);
    EXPECT_FALSE(has_control(r.err)) << r.err;
  }
}

}  // namespace
}  // namespace lp
