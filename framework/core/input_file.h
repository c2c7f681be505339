#pragma once
// Input files are checked and read the same way by every reader, so a missing file, a folder, a
// symbolic-link loop or an oversized file reads the same in every error line:
//   "cfg.json: no such file", "cfg.json: is a symbolic link to a missing file",
//   "cfg.json: cannot be read: Too many levels of symbolic links", "cfg.json: is a folder, expected a JSON file".
#include <cstdint>
#include <filesystem>
#include <string>

namespace lp {

// Why `path` cannot be read as an input (`expected` names what it should be: "a JSON file"), or
// "" when it can. A named FIFO is refused before anything opens it (it would block until a
// writer comes); an anonymous pipe (a shell's <(...)) and character devices are readable.
std::string input_problem(const std::filesystem::path& path, const std::string& expected);

// InputError "<path>: <problem>" unless input_problem() is "".
void check_input_file(const std::filesystem::path& path, const std::string& expected);

// Reads all of `path`, refusing more than `max_bytes`: from its size before reading, "<path>: is
// N bytes, more than the limit of <max_bytes> <limit_name> (LIGHTPLAN_MEMORY_BUDGET,
// docs/limits.md)"; a pipe while it is read, "<path>: is more than the limit of ...".
std::string read_input_file(const std::filesystem::path& path, std::uint64_t max_bytes, const std::string& limit_name,
                            const std::string& expected);

}  // namespace lp
