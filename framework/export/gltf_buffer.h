#pragma once
// The scene's one glTF buffer (gltf_export.h): its layout, and the file that holds its bytes
// while the scene is written. Internal to framework/export.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "framework/core/output_file.h"
#include "framework/export/pose_track.h"

namespace lp::gltf_detail {

inline constexpr std::size_t kUnused = static_cast<std::size_t>(-1);

// Byte offsets of every block, each 4-aligned: per scene shape (layer by layer) its positions
// (float VEC3) and indices (uint32), kUnused for shapes no instance uses; then, animated, the
// key times and the translation, rotation and scale keys, instance-major (instance i's keys of
// every frame together, as a sampler's output accessor must be).
struct BufferLayout {
  struct Shape {
    const lp::Shape* shape = nullptr;
    std::size_t positions = kUnused, indices = kUnused;
  };
  std::vector<Shape> shapes;
  bool animated = false;
  long long frames = 1;
  std::size_t instances = 0;
  std::size_t times = 0, translation = 0, rotation = 0, scale = 0;
  std::size_t total = 0;
};

BufferLayout plan_buffer(const std::vector<ExportLayer>& layers, const TrackSummary& track);

// Writes the geometry and times at once, then takes frames of keys (sample_poses' sink) in
// chunks of frames and writes each chunk's keys to their instance-major places. Errors are
// OutputErrors naming `name` (the scene the user asked for).
class BufferFile {
 public:
  BufferFile(const std::filesystem::path& path, const BufferLayout& layout, double fps, std::string name);
  ~BufferFile();
  BufferFile(const BufferFile&) = delete;
  BufferFile& operator=(const BufferFile&) = delete;
  void add(const FrameKeys& keys);
  void finish();  // flushes the last chunk and checks the file's size
  int fd() const { return fd_; }

 private:
  void pwrite_all(const void* data, std::size_t bytes, std::size_t offset);
  void flush();
  const BufferLayout& layout_;
  std::string name_;
  int fd_ = -1;
  long long chunk_frames_ = 1, chunk_first_ = 0, chunk_used_ = 0;
  std::vector<float> t_, r_, s_;  // instance-major within the chunk
};

}  // namespace lp::gltf_detail
