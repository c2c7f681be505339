// Outputs that cannot be written: an OutputError (exit 1, not bad input) naming the file the user
// asked for and the system's reason, with the previous file kept and no temporary left behind.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <string>
#include <type_traits>

#include "framework/core/error.h"
#include "framework/core/output_file.h"
#include "framework/pattern/pattern_io.h"
#include "tests/support/random_pattern.h"
#include "tests/support/test_support.h"

namespace lp {
namespace {

namespace fs = std::filesystem;

static_assert(!std::is_base_of_v<InputError, OutputError> && !std::is_base_of_v<OutputError, InputError>,
              "an output that cannot be written is not bad input (exit 1, not 2)");

fs::path temporary_of(const fs::path& target) { return target.string() + ".tmp-" + std::to_string(::getpid()); }

TEST(OutputError, MessageNamesTheFileAndTheReason) {
  EXPECT_EQ(test::message_of<OutputError>([] { fail_output("out/frame.0003.png", "No space left on device"); }),
            "out/frame.0003.png: cannot write: No space left on device");
}

TEST(OutputError, UncreatableTemporaryKeepsThePreviousFile) {
  test::TempDir dir;
  const fs::path target = dir / "notes.json";
  write_file_atomic(target, "previous\n");
  fs::create_directory(temporary_of(target));  // where the temporary would go: open() fails
  EXPECT_EQ(test::message_of<OutputError>([&] { write_file_atomic(target, "new\n"); }),
            target.string() + ": cannot write: Is a directory");
  EXPECT_EQ(test::read_text(target), "previous\n");
  fs::remove(temporary_of(target));
  EXPECT_EQ(test::count_files(dir.path()), 1);
}

TEST(OutputError, FailedRenameRemovesTheTemporary) {
  test::TempDir dir;
  const fs::path target = dir / "busy";
  fs::create_directory(target);  // a non-empty folder cannot be renamed over
  test::write_text(target / "inside", "x");
  EXPECT_EQ(test::message_of<OutputError>([&] { write_file_atomic(target, "new\n"); }),
            target.string() + ": cannot write: Is a directory");
  EXPECT_EQ(test::read_text(target / "inside"), "x");
  EXPECT_EQ(test::count_files(dir.path()), 0);  // the folder only, no temporary
}

TEST(OutputError, PatternJsonThatCannotBeWrittenIsAnOutputError) {
  test::TempDir dir;
  const fs::path target = dir / "run.pattern.json";
  fs::create_directory(temporary_of(target));
  EXPECT_EQ(test::message_of<OutputError>([&] { save_pattern(target, test::random_pattern(32, 32, 3, 4, 8, 1)); }),
            target.string() + ": cannot write: Is a directory");
  EXPECT_FALSE(fs::exists(target));
}

}  // namespace
}  // namespace lp
