#include "framework/core/output_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "framework/core/error.h"

namespace lp {

namespace fs = std::filesystem;

void check_output_path(const fs::path& path, bool force) {
  const fs::path folder = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) fail_input(path.string(), "output folder " + folder.string() + " does not exist");
  if (::access(folder.c_str(), W_OK) != 0) fail_input(path.string(), "output folder " + folder.string() + " is not writable");
  if (fs::is_directory(path, ec)) fail_input(path.string(), "is a folder, expected a file name");
  if (!force && fs::exists(path, ec)) fail_input(path.string(), "already exists (use --force to overwrite)");
}

OutputFile::OutputFile(fs::path target) : target_(std::move(target)) {
  temp_ = target_;
  temp_ += ".tmp-" + std::to_string(::getpid());
}

OutputFile::~OutputFile() {
  if (!committed_) {
    std::error_code ec;
    fs::remove(temp_, ec);
  }
}

void OutputFile::commit() {
  if (::rename(temp_.c_str(), target_.c_str()) != 0) {
    fail_output(target_.string(), std::strerror(errno));
  }
  committed_ = true;
}

void write_file_atomic(const fs::path& path, const std::string& bytes) {
  OutputFile out(path);
  {
    errno = 0;
    std::ofstream f(out.temp_path(), std::ios::binary | std::ios::trunc);
    if (!f) fail_output(path.string(), errno_reason());
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    f.close();  // flushes: a full disk shows here
    if (!f) fail_output(path.string(), errno_reason());
  }
  out.commit();
}

}  // namespace lp
