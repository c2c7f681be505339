#pragma once
// The importer's process, lightplan-import (app/import_main.cpp). Mutated files crashed assimp
// 5.2 inside its FBX and PLY importers (a double free in aiScene's destructor after a failed
// import, reads out of bounds, ai_asserts) and a COLLADA mutant ran for minutes, faults no check
// before assimp can foresee; so assimp runs in a small program of its own, one process per
// file, started by the program (assimp_isolate.cpp) with the request in a memory file, and
// limited: data (its own size plus the memory budget), CPU and wall time (max_seconds), the
// answer's size, no core dump, and it ends with its parent.
#include <filesystem>
#include <functional>
#include <string>
#include <string_view>

#include "framework/shape/assimp_loader.h"

namespace lp::assimp_detail {

using ShapeImport = std::function<AssimpMesh(std::string_view bytes, const std::string& name,
                                             const std::filesystem::path& base_dir, const AssimpLimits& limits)>;

// main() of lightplan-import, with `import` doing the work (import_assimp_here; the tests' fake
// helper passes one that misbehaves). Refuses to run by hand (exit 2); otherwise it writes one
// answer and ends (exit 0, or 3 for a request it cannot read), or dies of a signal or a limit.
int assimp_helper_main(int argc, char** argv, const ShapeImport& import);

// The import itself, assimp and the flattening, in the calling process: what lightplan-import
// runs (assimp_loader.cpp). Nothing else calls it: a malformed file can crash assimp.
AssimpMesh import_assimp_here(std::string_view bytes, const std::string& name, const std::filesystem::path& base_dir,
                              const AssimpLimits& limits);

}  // namespace lp::assimp_detail
