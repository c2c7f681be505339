#pragma once
// FBX, OBJ, COLLADA, PLY, STL and 3DS shapes through assimp (Debian's libassimp 5.2), with the
// meaning of a glTF shape (docs/shapes.md): every mesh of the node hierarchy flattened with its
// node's world transform (a mesh used by several nodes once per use), triangulated, turned into
// glTF's frame (+Y up, metres) from the file's own up axis and unit, as stored positions (the
// caller centres and unit-sizes them, as for glTF). Materials, textures, skins and animation are
// ignored with one warning each.
// Files are untrusted and assimp was not written for that, so what it would trust is checked
// first (assimp_precheck.cpp): the file size, the counts a PLY, STL or binary FBX header
// declares, and a COLLADA file's node instancing and an FBX file's model connections (a cycle
// would recurse without end, a chain of instances multiply). Every file assimp asks for goes through a file system
// confined to the shape's folder (assimp_io.cpp): no absolute paths, no "..", nothing through a symbolic link out of
// the folder, only regular files, each capped. Assimp logs nothing (its null logger). And assimp runs in a process of
// its own, lightplan-import (assimp_helper.h): mutated files crashed it inside its importers, past anything a check
// before it can see, so a crash or a hang is one error line.
#include <filesystem>
#include <string>
#include <vector>

#include "framework/shape/gltf_loader.h"
#include "framework/shape/mesh.h"

namespace lp {

// Whether `path` names a format this loader reads, by its extension (any letter case).
bool is_assimp_shape(const std::string& path);
// ".fbx .obj .dae .ply .stl .3ds", for messages.
const char* assimp_extensions();

// A file of these formats costs assimp up to about this many bytes of memory per byte of file at
// the peak of its load (measured 13-16: a 3.46 MB positions-only OBJ peaks at 55 MiB, a 3.43 MB
// deflated FBX at 46 MiB, the process's own 10 MiB included; benchmarks/RESULTS.md, "Shapes
// through assimp"), so files are capped at the memory budget over this (96 MiB at the default).
inline constexpr std::size_t kAssimpBytesPerFileByte = 16;
std::size_t default_max_assimp_bytes();

struct AssimpLimits {
  std::size_t max_file_bytes =
      default_max_assimp_bytes();  // the shape file, each file it names, an FBX's inflated arrays
  std::size_t max_triangles = default_max_triangles();
  std::size_t max_nodes = 1'000'000;  // nodes after instancing (a COLLADA file can multiply them)
  unsigned max_seconds = 120;         // the import's process is stopped after this (a 96 MiB OBJ takes ~3 s)
};

struct AssimpMesh {
  Mesh mesh;                          // positions in glTF's frame, as stored (no centring)
  std::vector<std::string> warnings;  // "leaf.fbx: materials ignored (3)"
};

// Fails with InputError "<path>: <what>" on any problem, a file with no triangles included.
AssimpMesh load_assimp(const std::filesystem::path& path, const AssimpLimits& limits = {});

// The same from bytes in memory: `name` (its extension) picks the format, and the files it
// names (an OBJ's .mtl) are read from `base_dir` and below.
AssimpMesh load_assimp_bytes(const std::string& bytes, const std::string& name, const std::filesystem::path& base_dir,
                             const AssimpLimits& limits = {});

}  // namespace lp
