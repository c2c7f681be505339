#pragma once
// Outputs appear whole or not at all: a writer fills "<name>.tmp-<pid>" beside the target and
// renames it over the target only on commit(), so a crash, an error or a full disk never leaves a
// half-written file in place of a good one.
#include <filesystem>
#include <string>

namespace lp {

// Checks that `path` can be written: its folder exists and is writable, and it is not a folder.
// An existing file is an error unless `force`. Fails with InputError naming the path.
void check_output_path(const std::filesystem::path& path, bool force);

class OutputFile {
 public:
  explicit OutputFile(std::filesystem::path target);
  ~OutputFile();  // removes the temporary unless committed
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  const std::filesystem::path& temp_path() const { return temp_; }
  const std::filesystem::path& target() const { return target_; }
  // Renames the temporary over the target; throws OutputError naming the target on failure.
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  bool committed_ = false;
};

// Writes `bytes` to `path` through an OutputFile (used for JSON and other text outputs); a file
// that cannot be written is an OutputError naming `path` and the system's reason.
void write_file_atomic(const std::filesystem::path& path, const std::string& bytes);

}  // namespace lp
