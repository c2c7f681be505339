#pragma once
// A pattern (and optionally its animation) as a glTF 2.0 scene (docs/export-format.md):
//   - per elemental shape, its unit mesh once (POSITION + indices, one buffer);
//   - per colour, one material (baseColorFactor = the colour through the sRGB EOTF);
//   - per (shape, colour) in use, a glTF mesh over the shape's accessors with that material
//     (glTF puts materials on primitives, not nodes, so this is how nodes of one shape differ in
//     colour without copying geometry);
//   - per instance, node "instance_NNNNN" with translation, rotation and scale (frame 0's pose);
//   - node "camera": the orthographic camera that reproduces the render;
//   - with poses (--frames N, even N = 1), animation "lightplan": translation, rotation and scale channels per
//     instance, LINEAR, one key per frame at time frame / fps, one shared time accessor.
#include <cstdint>
#include <filesystem>
#include <string>

#include <tiny_gltf.h>

#include "framework/export/pose_track.h"
#include "framework/export/scene_frame.h"
#include "framework/shape/shape.h"

namespace lp {

enum class GltfContainer {
  Glb,             // .glb: one file, the buffer in the BIN chunk
  GltfEmbedded,    // .gltf with the buffer as a base64 data URI
  GltfExternal,    // .gltf plus NAME.bin beside it
};

// .glb -> Glb, .gltf -> GltfEmbedded (or GltfExternal if `external_bin`); anything else fails.
GltfContainer container_for(const std::filesystem::path& out, bool external_bin);
// The .bin a GltfExternal output writes beside `out`.
std::filesystem::path external_bin_path(const std::filesystem::path& out);

struct GltfSceneInfo {
  std::size_t nodes = 0, meshes = 0, materials = 0, accessors = 0;
  std::size_t buffer_bytes = 0;
};

// Builds the scene in memory. `shapes` are indexed by Instance::shape.
tinygltf::Model build_gltf_scene(const Pattern& base, const ShapeSet& shapes, const PoseTrack& track,
                                 const SceneFrame& frame, GltfSceneInfo* info = nullptr);

// Writes through a temporary and renames, so `out` (and its .bin) appear whole or not at all.
// Returns the bytes written (all files).
std::uintmax_t write_gltf_scene(tinygltf::Model& model, const std::filesystem::path& out, GltfContainer container);

}  // namespace lp
