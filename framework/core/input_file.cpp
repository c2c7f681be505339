#include "framework/core/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "framework/core/error.h"
#include "framework/core/memory_budget.h"

namespace lp {

namespace {

std::string too_big(std::uint64_t size, std::uint64_t max_bytes, const std::string& limit_name, bool at_least) {
  // A pipe's size is known only as far as it was read: past the limit.
  return std::string("is ") + (at_least ? "" : std::to_string(size) + " bytes, ") + "more than the limit of " +
         format_bytes(max_bytes) + " " + limit_name + " (LIGHTPLAN_MEMORY_BUDGET, docs/limits.md)";
}

// A named FIFO blocks open() until a writer comes, deaf to Ctrl-C. A shell's <(...) is an
// anonymous pipe that already has its writer: its /dev/fd/N resolves to no file on disk.
bool is_named_fifo(const std::filesystem::path& path) {
  char* real = ::realpath(path.c_str(), nullptr);
  if (!real) return false;
  struct stat st {};
  const bool named = ::lstat(real, &st) == 0 && S_ISFIFO(st.st_mode);
  std::free(real);
  return named;
}

}  // namespace

std::string input_problem(const std::filesystem::path& path, const std::string& expected) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    const int err = errno;
    struct stat link {};
    if (err == ENOENT && ::lstat(path.c_str(), &link) == 0 && S_ISLNK(link.st_mode))
      return "is a symbolic link to a missing file";
    if (err == ENOENT || err == ENOTDIR) return "no such file";
    return std::string("cannot be read: ") + std::strerror(err);
  }
  if (S_ISDIR(st.st_mode)) return "is a folder, expected " + expected;
  if (S_ISSOCK(st.st_mode)) return "is a socket, expected " + expected;
  if (S_ISFIFO(st.st_mode) && is_named_fifo(path)) return "is a FIFO (named pipe), expected " + expected;
  if (::access(path.c_str(), R_OK) != 0) return std::string("cannot be read: ") + std::strerror(errno);
  return "";
}

void check_input_file(const std::filesystem::path& path, const std::string& expected) {
  if (const std::string p = input_problem(path, expected); !p.empty()) fail_input(path.string(), p);
}

std::string read_input_file(const std::filesystem::path& path, std::uint64_t max_bytes, const std::string& limit_name,
                            const std::string& expected) {
  check_input_file(path, expected);
  const std::string name = path.string();
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) fail_input(name, std::string("cannot be read: ") + std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && static_cast<std::uint64_t>(st.st_size) > max_bytes)
    fail_input(name, too_big(static_cast<std::uint64_t>(st.st_size), max_bytes, limit_name, false));
  std::string bytes;
  if (S_ISREG(st.st_mode)) bytes.reserve(static_cast<std::size_t>(st.st_size));
  char buf[65536];
  for (;;) {
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) fail_input(name, std::string("cannot be read: ") + std::strerror(errno));
    if (n == 0) break;
    if (bytes.size() + static_cast<std::size_t>(n) > max_bytes)
      fail_input(name, too_big(max_bytes, max_bytes, limit_name, true));
    bytes.append(buf, static_cast<std::size_t>(n));
  }
  return bytes;
}

}  // namespace lp
