#pragma once
// The assimp loader's parts, split so each stays small: assimp_io.cpp is the file system assimp
// sees (the shape from memory, every other file confined to its folder), assimp_precheck.cpp
// refuses what assimp would trust in a file before assimp reads it.
#include <cstddef>
#include <filesystem>
#include <list>
#include <string>
#include <string_view>
#include <vector>

#include <assimp/IOSystem.hpp>

#include "framework/shape/assimp_loader.h"

namespace lp::assimp_detail {

// Reads a whole regular file (no FIFO, device or folder), refusing more than `cap` bytes.
std::string read_regular_file(const std::filesystem::path& path, std::size_t cap, const std::string& where);

// Lower-case extension with its dot (".fbx"), "" if none.
std::string lower_extension(const std::string& name);

// Why a texture path would not be followed ("texture \"../x.png\": a \"..\" segment ..."), or ""
// if it is relative and stays in its folder. Textures are never opened, so this is only said.
std::string texture_problem(const std::string& path);

// Serves `main_name` from `main_bytes` and any other name assimp asks for from below `root`,
// refusing (and remembering why, for the one error line) an absolute path, a ".." segment, a path
// that resolves outside `root` through a symbolic link, anything but a regular file, and a file
// over the cap. Assimp catches exceptions from its I/O, so refusals are returned, not thrown.
class ConfinedIO : public Assimp::IOSystem {
 public:
  ConfinedIO(std::string main_name, std::string_view main_bytes, std::filesystem::path root, std::size_t cap);

  bool Exists(const char* file) const override;
  char getOsSeparator() const override { return '/'; }
  Assimp::IOStream* Open(const char* file, const char* mode = "rb") override;
  void Close(Assimp::IOStream* stream) override;
  bool CreateDirectory(const std::string&) override { return false; }
  bool ChangeDirectory(const std::string&) override { return false; }
  bool DeleteFile(const std::string&) override { return false; }

  // The first refusal ("refers to \"../x.mtl\": ... outside the shape's folder"), "" if none.
  const std::string& refusal() const { return refusal_; }

 private:
  // The checked path of `file` below root_, or "" (with refusal_ set) if it may not be read.
  std::filesystem::path resolve(const std::string& file) const;

  std::string main_name_;
  std::string_view main_bytes_;
  std::filesystem::path root_;
  std::size_t cap_;
  std::list<std::string> held_;  // bytes of opened external files, alive while assimp reads them
  mutable std::string refusal_;
};

// How deep a node tree may be, in the file and after instancing: assimp recurses once a level.
inline constexpr int kMaxNodeDepth = 256;

// Nodes as a file declares them, each with the nodes below it (nested or referenced).
struct NodeGraph {
  std::vector<std::vector<std::size_t>> children;
  std::vector<char> has_parent;
};
// Fails with `cyclic` on a cycle, "<what> are nested deeper than 256 levels", or "<what> are
// more than <max_nodes> (the limit)" counting every node once per path to it.
void check_node_graph(const NodeGraph& g, const std::string& name, const std::string& cyclic, const std::string& what,
                      const AssimpLimits& limits);

// Runs import_assimp_here in the importer's process (assimp_helper.h; assimp_isolate.cpp) and
// returns its mesh, or throws the InputError it threw; a process that crashes, overruns the
// memory budget or limits.max_seconds, or sends back anything but a well-formed mesh, is an
// InputError naming the file.
AssimpMesh run_isolated(std::string_view bytes, const std::string& name, const std::filesystem::path& base_dir,
                        const AssimpLimits& limits);

// Where lightplan-import is: LIGHTPLAN_IMPORT_HELPER if set (for tests; InputError naming the
// variable if it is not an executable file), else beside the code: the running executable
// (/proc/self/exe) or, in the Python module, the module alone; else one folder up in a build
// tree; else, for an installed module, in the bindir found from the module's own folder (never
// the bindir configured: DESTDIR and moved installs). Never through PATH. std::runtime_error
// naming the folders looked in if it is nowhere.
std::string import_helper_path();

// Refuses, before assimp reads them, the things in `bytes` it would trust: declared counts over
// the limits or over what the file could hold, and COLLADA node instancing that is cyclic or
// expands to more than the node limit. `ext` is lower_extension(name).
void precheck(const std::string& bytes, const std::string& name, const std::string& ext, const AssimpLimits& limits);

// The parts of precheck, by format.
void precheck_ply(const std::string& bytes, const std::string& name, const AssimpLimits& limits);
void precheck_stl(const std::string& bytes, const std::string& name, const AssimpLimits& limits);
void precheck_fbx(const std::string& bytes, const std::string& name, const AssimpLimits& limits);
void precheck_collada(const std::string& bytes, const std::string& name, const AssimpLimits& limits);

}  // namespace lp::assimp_detail
