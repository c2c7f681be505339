#include "tests/support/hostile.h"

#include <gtest/gtest.h>
#include <sys/mount.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/sysmacros.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <fstream>

namespace lp::test {

namespace fs = std::filesystem;

Snapshot snapshot(const fs::path& root) {
  Snapshot s;
  for (auto it = fs::recursive_directory_iterator(root); it != fs::recursive_directory_iterator(); ++it) {
    const fs::path& p = it->path();
    const std::string rel = p.lexically_relative(root).string();
    struct stat st {};
    ::lstat(p.c_str(), &st);
    if (S_ISREG(st.st_mode)) s[rel] = read_text(p);
    else if (S_ISLNK(st.st_mode)) s[rel] = "<symlink -> " + fs::read_symlink(p).string() + ">";
    else if (S_ISFIFO(st.st_mode)) s[rel] = "<fifo>";
    else if (S_ISCHR(st.st_mode)) s[rel] = "<char device>";
    else if (S_ISSOCK(st.st_mode)) s[rel] = "<socket>";
    else if (S_ISDIR(st.st_mode)) s[rel] = "<folder>";
    else s[rel] = "<other>";
  }
  return s;
}

std::vector<std::string> changes(const Snapshot& before, const Snapshot& after) {
  std::vector<std::string> out;
  for (const auto& [k, v] : before) {
    auto it = after.find(k);
    if (it == after.end() || it->second != v) out.push_back(k);
  }
  for (const auto& [k, v] : after)
    if (!before.count(k)) out.push_back(k);
  std::sort(out.begin(), out.end());
  return out;
}

void make_socket(const fs::path& path) {
  const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  ASSERT_LT(path.string().size(), sizeof addr.sun_path);
  std::strcpy(addr.sun_path, path.c_str());
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr), 0) << std::strerror(errno);
  ::close(fd);
}

TmpfsMount::TmpfsMount(const fs::path& dir, const std::string& size) : dir_(dir) {
  fs::create_directories(dir);
  ok_ = ::mount("tmpfs", dir.c_str(), "tmpfs", 0, ("size=" + size).c_str()) == 0;
  if (!ok_) why_ = std::strerror(errno);
}

TmpfsMount::~TmpfsMount() {
  if (ok_) ::umount2(dir_.c_str(), MNT_DETACH);
}

void TmpfsMount::fill() const {
  std::ofstream f(dir_ / "filler", std::ios::binary);
  const std::string block(4096, 'x');
  while (f.write(block.data(), static_cast<std::streamsize>(block.size()))) {
  }
  f.close();
  std::ofstream g(dir_ / "filler2", std::ios::binary);
  while (g.put('x')) {
  }
}

bool TmpfsMount::remount_read_only() const {
  return ::mount("tmpfs", dir_.c_str(), "tmpfs", MS_REMOUNT | MS_RDONLY, nullptr) == 0;
}

bool make_char_device(const fs::path& path) { return ::mknod(path.c_str(), S_IFCHR | 0666, makedev(1, 3)) == 0; }

void expect_error(const CliResult& r, int code, const std::string& starts, const std::string& contains) {
  EXPECT_EQ(r.exit_code, code) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(r.err.rfind("lightplan: error: " + starts, 0), 0u) << r.err;
  EXPECT_NE(r.err.find(contains), std::string::npos) << "expected \"" << contains << "\" in: " << r.err;
}

}  // namespace lp::test
