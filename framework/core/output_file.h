#pragma once
// Outputs appear whole or not at all: a writer fills "<name>.tmp-<pid>" beside the target and
// renames it over the target only on commit(), so a crash, an error or a full disk never leaves a
// half-written file in place of a good one.
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace lp {

// Checks that `path` can be written, before any work. Outputs only ever replace regular files:
// a folder, device, FIFO or socket at `path` (or at the end of a symbolic link there) is refused,
// `force` or not, and so is a symbolic link to a missing file, which is left alone (writing
// through it would create a file elsewhere; removing it would lose the user's link). These, and a
// folder that cannot be written, are OutputErrors (exit code 1): "<path>: cannot write: <why>".
// An existing regular file is an InputError unless `force`. A missing folder is fine when its
// nearest existing ancestor is a writable folder: the command makes it (make_output_folders) once
// every input has been checked, so bad input leaves no folder behind.
void check_output_path(const std::filesystem::path& path, bool force);

// Makes the missing folders of these output files (as mkdir -p does), the last step before a
// command writes; a folder that cannot be made is an OutputError naming the output.
void make_output_folders(const std::vector<std::filesystem::path>& outputs);

// The same two steps for a folder that is itself the output (animate's frames): before any work,
// check_output_folder() refuses a file in its place (InputError) and, as check_output_path() does
// for a file's folder, a missing folder whose nearest existing ancestor cannot be written
// (OutputError); make_output_folder() makes it and proves it writable with a probe file.
void check_output_folder(const std::filesystem::path& folder);
void make_output_folder(const std::filesystem::path& folder);

// Why an output must not replace what is at `path` ("is a FIFO (named pipe)", ...), or "" when
// nothing or a regular file is there (through a symbolic link too).
std::string replace_problem(const std::filesystem::path& path);

// Refuses, with an InputError (exit code 2) before any work, an output that is one of the
// command's inputs: the same device and inode, or the same real path. A command never writes
// over what it was given to read (`-o guide.png`, `--diff` naming the guide, ...).
void refuse_outputs_over_inputs(const std::vector<std::filesystem::path>& outputs,
                                const std::vector<std::filesystem::path>& inputs);

class OutputFile {
 public:
  explicit OutputFile(std::filesystem::path target);
  ~OutputFile();  // removes the temporary unless committed
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  const std::filesystem::path& temp_path() const { return temp_; }
  const std::filesystem::path& target() const { return target_; }
  // Renames the temporary over the target; throws OutputError naming the target on failure, or
  // when something other than a regular file appeared at the target meanwhile (replace_problem).
  void commit();
  // Writes `bytes` to the temporary and commits it while the temporary is still open for writing:
  // a file system cannot be remounted read-only under an open file (EBUSY), so it cannot happen
  // between the write and the rename, where it would leave a temporary no one can remove.
  void commit_bytes(std::string_view bytes);

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  int slot_ = -1;  // where temporaries.h remembers temp_ for a terminating signal
  bool committed_ = false;
};

// Writes `bytes` to `path` through an OutputFile (used for JSON and other text outputs); a file
// that cannot be written is an OutputError naming `path` and the system's reason.
void write_file_atomic(const std::filesystem::path& path, const std::string& bytes);

}  // namespace lp
