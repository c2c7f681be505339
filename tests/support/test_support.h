#pragma once
// Shared helpers for the test suites: a scratch folder per test, running the lightplan binary as
// a user would (capturing its output and exit code, or in the background for tests that stop
// it), and the message of an expected exception.
#include <gtest/gtest.h>
#include <sys/types.h>

#include <exception>
#include <filesystem>
#include <string>
#include <vector>

namespace lp::test {

// A fresh folder under the system temp dir, removed when the object dies.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
  long max_rss_kb = 0;  // the program's peak resident memory
};

// Runs the built `lightplan` with these arguments (no shell involved), in `cwd` if given.
CliResult run_cli(const std::vector<std::string>& args, const std::filesystem::path& cwd = {});
// Starts the built `lightplan` with these arguments without waiting for it (for tests that
// interrupt or kill a run), stdout and stderr to `log`. The caller reaps it with waitpid.
pid_t spawn_cli(const std::vector<std::string>& args, const std::filesystem::path& log);
// Waits up to `seconds` for `path` to appear (a spawned run's file); true if it did.
bool wait_for_file(const std::filesystem::path& path, double seconds);
// Runs any program (an absolute path) the same way.
CliResult run_program(const std::string& binary, const std::vector<std::string>& args,
                      const std::filesystem::path& cwd = {});
// The absolute path of `name` on PATH, or "" if it is not there.
std::string find_on_path(const std::string& name);
// The same with environment changes: each "NAME=value" replaces NAME (or adds it).
CliResult run_cli_env(const std::vector<std::string>& args, const std::vector<std::string>& env,
                      const std::filesystem::path& cwd = {});
CliResult run_program_env(const std::string& binary, const std::vector<std::string>& args,
                          const std::vector<std::string>& env, const std::filesystem::path& cwd = {});

void write_text(const std::filesystem::path& path, const std::string& text);
std::string read_text(const std::filesystem::path& path);

// The repository's own folder (for bundled assets).
std::filesystem::path source_dir();

// A TCP connection to 127.0.0.1:port whose reads time out after `seconds`; -1 if refused.
int loopback_connection(int port, int seconds = 20);
// Everything the peer sends on `s` until it closes (or a read times out).
std::string read_until_closed(int s);

// Number of regular files directly in `dir` (tests that check nothing half-written is left).
int count_files(const std::filesystem::path& dir);

// The message of the E that f() throws; a test failure and "" if it throws nothing or another type.
template <class E, class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected another exception, got: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected an exception, nothing thrown";
  return {};
}

}  // namespace lp::test
