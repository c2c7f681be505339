#include "framework/core/output_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>

#include "framework/core/error.h"
#include "framework/core/temporaries.h"

namespace lp {

namespace fs = std::filesystem;

namespace {

std::string kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a folder";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// The same file: one device and inode, or (for names not there yet) one real path.
bool same_file(const fs::path& a, const fs::path& b) {
  struct stat sa {
  }, sb{};
  if (::stat(a.c_str(), &sa) == 0 && ::stat(b.c_str(), &sb) == 0)
    return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
  std::error_code ea, eb;
  const fs::path ra = fs::weakly_canonical(fs::absolute(a), ea), rb = fs::weakly_canonical(fs::absolute(b), eb);
  return !ea && !eb && ra == rb;
}

}  // namespace

std::string replace_problem(const fs::path& path) {
  struct stat link {};
  if (::lstat(path.c_str(), &link) != 0) return "";  // nothing there (or its folder is the problem)
  struct stat st = link;
  if (S_ISLNK(link.st_mode) && ::stat(path.c_str(), &st) != 0) {
    if (errno == ENOENT)
      return "is a symbolic link to a missing file; it is left alone (remove it, or name another output)";
    return std::string("is a symbolic link that cannot be followed (") + std::strerror(errno) + "); it is left alone";
  }
  if (S_ISREG(st.st_mode)) return "";
  if (S_ISDIR(st.st_mode)) return "is a folder, expected a file name";
  return "is " + kind_of(st.st_mode) + "; outputs only replace regular files";
}

namespace {

// A missing folder is made once every input has been checked (make_output_folder[s]); before
// that its nearest existing ancestor must be a folder that can be written. `subject` names the
// output in the message.
void check_folder_for(const fs::path& subject, const fs::path& folder) {
  std::error_code ec;
  fs::path existing = folder;
  while (!fs::exists(fs::symlink_status(existing, ec))) {
    if (!existing.has_parent_path()) {  // "frames": relative to the working folder
      existing = ".";
      break;
    }
    if (existing.parent_path() == existing) break;
    existing = existing.parent_path();
  }
  if (!fs::is_directory(existing, ec))
    fail_input(subject.string(), "output folder " + folder.string() + ": " + existing.string() + " is not a folder");
  if (::access(existing.c_str(), W_OK) != 0)
    fail_output(subject.string(),
                "output folder " + existing.string() + " is not writable (" + std::strerror(errno) + ")");
}

// mkdir -p, an OutputError naming `subject` when it cannot be done.
void create_folder(const fs::path& subject, const fs::path& folder) {
  std::error_code ec;
  if (fs::is_directory(folder, ec)) return;
  fs::create_directories(folder, ec);
  if (ec) fail_output(subject.string(), "cannot create the output folder " + folder.string() + ": " + ec.message());
}

}  // namespace

void check_output_path(const fs::path& path, bool force) {
  const fs::path folder = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  std::error_code ec;
  check_folder_for(path, folder);
  if (const std::string problem = replace_problem(path); !problem.empty()) fail_output(path.string(), problem);
  if (!force && fs::exists(path, ec)) fail_input(path.string(), "already exists (use --force to overwrite)");
}

void check_output_folder(const fs::path& folder) {
  std::error_code ec;
  if (fs::exists(folder, ec) && !fs::is_directory(folder, ec)) fail_input(folder.string(), "is not a folder");
  check_folder_for(folder, folder);
}

void make_output_folders(const std::vector<fs::path>& outputs) {
  for (const fs::path& out : outputs)
    if (!out.parent_path().empty()) create_folder(out, out.parent_path());
}

void make_output_folder(const fs::path& folder) {
  check_output_folder(folder);
  create_folder(folder, folder);
  // access() says yes to root on some read-only setups: a probe file proves the folder writable.
  const fs::path probe = folder / (".lightplan-probe-" + std::to_string(::getpid()));
  const int fd = ::open(probe.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd < 0)
    fail_output(folder.string(),
                "output folder " + folder.string() + " is not writable (" + std::strerror(errno) + ")");
  ::close(fd);
  ::unlink(probe.c_str());
}

void refuse_outputs_over_inputs(const std::vector<fs::path>& outputs, const std::vector<fs::path>& inputs) {
  for (const fs::path& out : outputs)
    for (const fs::path& in : inputs)
      if (!in.empty() && !out.empty() && same_file(out, in))
        fail_input(out.string(),
                   "is the input " + in.string() + "; a command never writes over its inputs (name another output)");
}

OutputFile::OutputFile(fs::path target) : target_(std::move(target)) {
  temp_ = target_;
  temp_ += ".tmp-" + std::to_string(::getpid());
  slot_ = remember_temporary(temp_.c_str());
}

OutputFile::~OutputFile() {
  forget_temporary(slot_);
  if (!committed_) {
    std::error_code ec;
    fs::remove(temp_, ec);
  }
}

void OutputFile::commit() {
  if (const std::string problem = replace_problem(target_); !problem.empty() && problem.rfind("is a folder", 0) != 0)
    fail_output(target_.string(), problem);  // a folder: rename() says so itself
  if (::rename(temp_.c_str(), target_.c_str()) != 0) {
    fail_output(target_.string(), std::strerror(errno));
  }
  forget_temporary(slot_);
  slot_ = -1;
  committed_ = true;
}

void OutputFile::commit_bytes(std::string_view bytes) {
  const int fd = ::open(temp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail_output(target_.string(), std::strerror(errno));
  struct Closer {
    int fd;
    ~Closer() {
      if (fd >= 0) ::close(fd);
    }
  } open_file{fd};
  const char* data = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail_output(target_.string(), std::strerror(n < 0 ? errno : ENOSPC));
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  commit();
  open_file.fd = -1;
  if (::close(fd) != 0) fail_output(target_.string(), std::strerror(errno));
}

void write_file_atomic(const fs::path& path, const std::string& bytes) {
  OutputFile out(path);
  out.commit_bytes(bytes);
}

}  // namespace lp
