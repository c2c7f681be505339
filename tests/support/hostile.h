#pragma once
// Helpers for the hostile-input tests (issue #18): what a folder holds, byte for byte, before and
// after a command (so a test can say the inputs are untouched and nothing appeared outside the
// output path), special files to point outputs at, and the one-error-line check.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "tests/support/test_support.h"

namespace lp::test {

// Every entry under `root`, by path relative to it: a regular file's bytes, or for anything else
// a tag naming its type ("<fifo>", "<symlink -> target>", "<char device>", "<socket>", "<folder>").
using Snapshot = std::map<std::string, std::string>;
Snapshot snapshot(const std::filesystem::path& root);

// The relative paths added, removed or changed between two snapshots, sorted.
std::vector<std::string> changes(const Snapshot& before, const Snapshot& after);

// A UNIX socket bound at `path` (closed at once: the socket file stays).
void make_socket(const std::filesystem::path& path);
// A character device node with the numbers of /dev/null (1, 3); false where mknod is not allowed.
bool make_char_device(const std::filesystem::path& path);

// A small tmpfs mounted for one test (needs root and CAP_SYS_ADMIN); unmounted when done.
class TmpfsMount {
 public:
  TmpfsMount(const std::filesystem::path& dir, const std::string& size);
  ~TmpfsMount();
  TmpfsMount(const TmpfsMount&) = delete;
  TmpfsMount& operator=(const TmpfsMount&) = delete;
  bool ok() const { return ok_; }
  const std::string& why() const { return why_; }
  // Fills the file system to the last byte, so the next write anywhere on it fails with ENOSPC.
  void fill() const;
  bool remount_read_only() const;

 private:
  std::filesystem::path dir_;
  bool ok_ = false;
  std::string why_;
};

// Exactly one line on stderr, "lightplan: error: " + `starts` + ..., containing `contains`, and
// exit code `code`.
void expect_error(const CliResult& r, int code, const std::string& starts, const std::string& contains);

}  // namespace lp::test
