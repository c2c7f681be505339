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
#include <functional>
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
  std::size_t keys_offset = 0;  // where the animation keys start in the buffer (its end if none)
};

// Builds the scene in memory. `shapes` are indexed by Instance::shape. A track without keys (from
// sample_poses_in_chunks) lays them out all the same, but buffer 0 then holds only the bytes
// before info->keys_offset: the keys are streamed from a KeyFile by write_gltf_scene_streamed.
tinygltf::Model build_gltf_scene(const Pattern& base, const ShapeSet& shapes, const PoseTrack& track,
                                 const SceneFrame& frame, GltfSceneInfo* info = nullptr);

// Writes through a temporary and renames, so `out` (and its .bin) appear whole or not at all.
// Returns the bytes written (all files).
std::uintmax_t write_gltf_scene(tinygltf::Model& model, const std::filesystem::path& out, GltfContainer container);

// The animation keys of an export too large to hold in memory (20,000 instances x 1,000 frames
// are 800 MB), in a temporary file beside the output (OUT.keys.tmp-PID, removed when done), laid
// out as the scene's buffer holds them from keys_offset on: every instance's translations, then
// rotations, then scales, each instance's frames contiguous. Chunks of frames (frame-major, from
// the motion) are written where their keys go; a write that fails is an OutputError naming `out`.
class KeyFile {
 public:
  KeyFile(const std::filesystem::path& out, std::size_t instances, long long frames);
  ~KeyFile();
  KeyFile(const KeyFile&) = delete;
  KeyFile& operator=(const KeyFile&) = delete;
  void write(long long first, const PoseTrack& chunk);
  // Calls `block` with the file's bytes in order, a block at a time.
  void read_blocks(const std::function<void(const unsigned char*, std::size_t)>& block) const;
  std::uint64_t bytes() const { return static_cast<std::uint64_t>(instances_) * static_cast<std::uint64_t>(frames_) * kKeyBytes; }

 private:
  std::filesystem::path out_, path_;
  std::size_t instances_;
  long long frames_;
  int fd_ = -1;
};

// write_gltf_scene for a scene built from a track without keys: the buffer's first
// info.keys_offset bytes from the model, the rest from `keys` (null for a scene without
// animation), copied a block at a time into the .glb's BIN chunk, the .bin, or the embedded
// base64 text, so memory holds the scene's JSON and one block, never the keys.
std::uintmax_t write_gltf_scene_streamed(tinygltf::Model& model, const std::filesystem::path& out, GltfContainer container,
                                         const GltfSceneInfo& info, const KeyFile* keys);

}  // namespace lp
