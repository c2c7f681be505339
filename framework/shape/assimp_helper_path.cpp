// Where lightplan-import is (assimp_internal.h). Found from where this code was loaded, never
// through PATH or the working folder: a program of that name there could be anyone's. The
// executable is /proc/self/exe; the Python module is a shared object, found by the address of
// this code (its name as the interpreter loaded it), and only from there: the interpreter's own
// folder (/usr/bin) may hold another build's importer. In a build tree the tests, benchmarks,
// fuzz targets and the module sit one folder below the programs; an installed module finds the
// helper by the way from its folder to the bindir (build::module_to_bindir), which holds under
// DESTDIR, `cmake --install --prefix` and a copied install, where the configured bindir did not.
#include <link.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <vector>

#include "lightplan/build_info.h"
#include "framework/core/error.h"
#include "framework/shape/assimp_internal.h"

namespace lp::assimp_detail {

namespace fs = std::filesystem;

namespace {

constexpr const char* kHelperProgram = "lightplan-import";

bool is_helper_program(const fs::path& p) {
  struct stat st {};
  return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(p.c_str(), X_OK) == 0;
}

// The shared object holding this function, "" if it is the executable itself (whose entry in
// the loader's list has no name: dladdr would give argv[0], which may be a name from PATH).
fs::path own_shared_object() {
  struct Search {
    std::uintptr_t address;
    fs::path found;
  } search{reinterpret_cast<std::uintptr_t>(&own_shared_object), {}};
  dl_iterate_phdr(
      [](dl_phdr_info* info, std::size_t, void* data) {
        auto& s = *static_cast<Search*>(data);
        for (int i = 0; i < info->dlpi_phnum; ++i) {
          const auto& ph = info->dlpi_phdr[i];
          const std::uintptr_t start = info->dlpi_addr + ph.p_vaddr;
          if (ph.p_type == PT_LOAD && s.address >= start && s.address < start + ph.p_memsz) {
            if (info->dlpi_name != nullptr && info->dlpi_name[0] == '/') s.found = info->dlpi_name;
            return 1;
          }
        }
        return 0;
      },
      &search);
  return search.found;
}

// The folders the helper may be in, most likely first: beside the code, the program folder above
// a build tree's subfolder, and for an installed module its bindir.
std::vector<fs::path> helper_folders() {
  std::vector<fs::path> folders;
  std::error_code ec;
  fs::path code;
  const fs::path so = own_shared_object();
  if (so.empty()) {
    code = fs::read_symlink("/proc/self/exe", ec).parent_path();
  } else {
    code = fs::weakly_canonical(so, ec).parent_path();
  }
  if (ec || code.empty()) return folders;
  folders.push_back(code);
  if (fs::exists(code.parent_path() / "CMakeCache.txt")) folders.push_back(code.parent_path());
  if (!so.empty() && *build::module_to_bindir) folders.push_back((code / build::module_to_bindir).lexically_normal());
  return folders;
}

// The helper's path, or "" with the folders looked in added to `looked`.
std::string search_helper(std::string& looked) {
  for (const fs::path& d : helper_folders()) {
    if (is_helper_program(d / kHelperProgram)) return d / kHelperProgram;
    if (!looked.empty()) looked += ", ";
    looked += d.string();
  }
  return "";
}

}  // namespace

std::string import_helper_path() {
  if (const char* env = std::getenv("LIGHTPLAN_IMPORT_HELPER"); env != nullptr && *env != '\0') {
    if (!is_helper_program(env))
      fail_input("LIGHTPLAN_IMPORT_HELPER", "\"" + printable(env) + "\" is not an executable file");
    return env;
  }
  static std::string looked;
  static const std::string found = search_helper(looked);
  if (found.empty())
    throw std::runtime_error(std::string("cannot find ") + kHelperProgram + ", the program that reads " +
                             assimp_extensions() + " shapes, in " + printable(looked) +
                             " (reinstall, or name it in LIGHTPLAN_IMPORT_HELPER)");
  return found;
}

}  // namespace lp::assimp_detail
