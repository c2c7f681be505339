#pragma once
// A pattern, or a layered scene, and optionally its animation as a glTF 2.0 scene
// (docs/export-format.md):
//   - per elemental shape in use, its unit mesh once (POSITION + indices, one buffer);
//   - per colour, one material (baseColorFactor = the colour through the sRGB EOTF);
//   - per (shape, colour) in use, a glTF mesh over the shape's accessors with that material
//     (glTF puts materials on primitives, not nodes, so this is how nodes of one shape differ in
//     colour without copying geometry);
//   - per instance, node "instance_NNNNN" with translation, rotation and scale (frame 0's pose);
//     a layered scene also has, per layer, a node named after the layer whose children are its
//     instances ("<layer>/instance_NNNNN", numbered within the layer);
//   - node "camera": the orthographic camera that reproduces the render;
//   - with poses (--frames N, even N = 1), animation "lightplan": translation, rotation and scale
//     channels per instance, LINEAR, one key per frame at time frame / fps, one shared time accessor.
// The keys go to the buffer as they are sampled (pose_track.h), through a file beside the output,
// so memory holds a chunk of frames and the scene's JSON, never the whole track.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "framework/export/pose_track.h"
#include "framework/export/scene_frame.h"

namespace lp {

enum class GltfContainer {
  Glb,           // .glb: one file, the buffer in the BIN chunk
  GltfEmbedded,  // .gltf with the buffer as a base64 data URI
  GltfExternal,  // .gltf plus NAME.bin beside it
};

// .glb -> Glb, .gltf -> GltfEmbedded (or GltfExternal if `external_bin`); anything else fails.
GltfContainer container_for(const std::filesystem::path& out, bool external_bin);
// The .bin a GltfExternal output writes beside `out`.
std::filesystem::path external_bin_path(const std::filesystem::path& out);

struct GltfSceneInfo {
  std::size_t nodes = 0, meshes = 0, materials = 0, accessors = 0;
  std::size_t buffer_bytes = 0;
  long long frames = 1;
  double fps = 0.0;
};

// Samples every layer's poses once (each frame's keys also go to `on_frame`, if given: the point
// clouds), and writes the scene through temporaries renamed into place, so `out` (and its .bin)
// appear whole or not at all. Returns the bytes written (all files). InputError when the keys
// would exceed `max_key_bytes`; OutputError naming the file when it cannot be written.
std::uintmax_t export_gltf_scene(const std::vector<ExportLayer>& layers, const SceneFrame& frame,
                                 const std::filesystem::path& out, GltfContainer container,
                                 const std::function<void(const FrameKeys&)>& on_frame, std::size_t max_key_bytes,
                                 GltfSceneInfo* info = nullptr);

}  // namespace lp
