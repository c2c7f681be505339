#include "framework/core/output_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>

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
    throw std::runtime_error(target_.string() + ": cannot move the finished file into place: " + std::strerror(errno));
  }
  committed_ = true;
}

void write_file_atomic(const fs::path& path, const std::string& bytes) {
  OutputFile out(path);
  {
    std::ofstream f(out.temp_path(), std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error(path.string() + ": cannot create file: " + std::strerror(errno));
    f.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    f.flush();
    if (!f) throw std::runtime_error(path.string() + ": write failed: " + std::strerror(errno));
  }
  out.commit();
}

}  // namespace lp
