#pragma once
// glTF 2.0 (.gltf with embedded data URIs or external .bin, and .glb) through tinygltf. Every mesh
// primitive reachable from the default scene (or scene 0, or every root node when no scene is
// given) is flattened, with its node's world transform applied, into one triangle mesh.
// Files are untrusted: tinygltf's file-system callbacks are replaced by ones that never expand
// paths (CVE-2022-3008), URIs that are absolute, contain "..", or leave the asset's folder are
// refused, and every accessor and buffer view is checked against its buffer.
#include <filesystem>
#include <string>
#include <vector>

#include "framework/shape/mesh.h"

namespace lp {

// What one triangle of a shape costs at the peak of its use: measured 114 bytes to render and
// 240 bytes to optimize with (the file, tinygltf's copy, the flattened mesh, the rasterizer's
// tables). The triangle limit is the memory budget over this: 6,291,456 at the default budget.
inline constexpr std::size_t kBytesPerTriangle = 256;
std::size_t default_max_triangles();
std::size_t default_max_gltf_bytes();  // a quarter of the memory budget, at most 512 MiB

struct GltfLimits {
  std::size_t max_file_bytes = default_max_gltf_bytes();  // the .gltf/.glb and each external buffer
  std::size_t max_triangles = default_max_triangles();
};

struct GltfMesh {
  Mesh mesh;                          // world-space positions, as stored (no centring)
  std::vector<std::string> warnings;  // e.g. "leaf.gltf: mesh 2 primitive 0: POINTS skipped"
};

// Fails with InputError "<path>: <what>" on any problem, including a file with no triangles.
GltfMesh load_gltf(const std::filesystem::path& path, const GltfLimits& limits = {});

// The same from bytes in memory; `name` decides .glb vs .gltf by its extension (or the GLB magic)
// and external URIs resolve against `base_dir`.
GltfMesh load_gltf_bytes(const std::string& bytes, const std::string& name, const std::filesystem::path& base_dir,
                         const GltfLimits& limits = {});

}  // namespace lp
