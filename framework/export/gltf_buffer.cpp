#include "framework/export/gltf_buffer.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

#include "framework/core/error.h"

namespace lp::gltf_detail {

namespace {

std::size_t aligned(std::size_t n) { return (n + 3) & ~std::size_t{3}; }

// Keys are gathered this many bytes at a time before they go to their places in the file.
constexpr std::size_t kChunkBytes = std::size_t{64} << 20;

}  // namespace

BufferLayout plan_buffer(const std::vector<ExportLayer>& layers, const TrackSummary& track) {
  BufferLayout b;
  b.animated = track.fps > 0.0 && track.instances > 0;  // sampled from poses, even a single frame
  b.frames = track.frames;
  b.instances = track.instances;
  for (const auto& l : layers) {
    std::vector<bool> used(l.shapes->size(), false);
    for (const auto& in : l.base->instances) {
      if (in.shape < 0 || static_cast<std::size_t>(in.shape) >= l.shapes->size())
        throw std::logic_error("export: instance shape index out of range");
      used[in.shape] = true;
    }
    for (std::size_t s = 0; s < l.shapes->size(); ++s) {
      BufferLayout::Shape sh;
      sh.shape = (*l.shapes)[s].get();
      if (used[s]) {
        sh.positions = b.total;
        b.total = aligned(b.total + sh.shape->mesh.positions.size() * 12);
        sh.indices = b.total;
        b.total = aligned(b.total + sh.shape->mesh.triangles.size() * 12);
      }
      b.shapes.push_back(sh);
    }
  }
  if (b.animated) {
    const std::size_t keys = b.instances * static_cast<std::size_t>(b.frames);
    b.times = b.total;
    b.total = aligned(b.total + static_cast<std::size_t>(b.frames) * 4);
    b.translation = b.total;
    b.rotation = b.translation + keys * 12;
    b.scale = b.rotation + keys * 16;
    b.total = b.scale + keys * 12;
  }
  return b;
}

BufferFile::BufferFile(const std::filesystem::path& path, const BufferLayout& layout, double fps, std::string name)
    : layout_(layout), name_(std::move(name)) {
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) fail_output(name_, std::strerror(errno));
  for (const auto& sh : layout.shapes) {
    if (sh.positions == kUnused) continue;
    const auto& pos = sh.shape->mesh.positions;
    std::vector<float> f(pos.size() * 3);
    for (std::size_t i = 0; i < pos.size(); ++i)
      for (int c = 0; c < 3; ++c) f[i * 3 + c] = static_cast<float>(pos[i][c]);
    pwrite_all(f.data(), f.size() * 4, sh.positions);
    pwrite_all(sh.shape->mesh.triangles.data(), sh.shape->mesh.triangles.size() * 12, sh.indices);
  }
  if (!layout.animated) return;
  std::vector<float> times(static_cast<std::size_t>(layout.frames));
  for (std::size_t k = 0; k < times.size(); ++k) times[k] = static_cast<float>(static_cast<double>(k) / fps);
  pwrite_all(times.data(), times.size() * 4, layout.times);
  const std::size_t per_frame = std::max<std::size_t>(1, layout.instances * kKeyBytes);
  chunk_frames_ = std::clamp<long long>(static_cast<long long>(kChunkBytes / per_frame), 1, layout.frames);
  t_.resize(layout.instances * chunk_frames_ * 3);
  r_.resize(layout.instances * chunk_frames_ * 4);
  s_.resize(layout.instances * chunk_frames_ * 3);
}

BufferFile::~BufferFile() {
  if (fd_ >= 0) ::close(fd_);
}

void BufferFile::pwrite_all(const void* data, std::size_t bytes, std::size_t offset) {
  const auto* p = static_cast<const char*>(data);
  while (bytes > 0) {
    const ssize_t n = ::pwrite(fd_, p, bytes, static_cast<off_t>(offset));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail_output(name_, std::strerror(n < 0 ? errno : ENOSPC));
    p += n;
    offset += static_cast<std::size_t>(n);
    bytes -= static_cast<std::size_t>(n);
  }
}

void BufferFile::add(const FrameKeys& keys) {
  if (!layout_.animated) return;  // a still scene's nodes carry frame 0 themselves
  if (keys.frame != chunk_first_ + chunk_used_ || keys.instances != layout_.instances)
    throw std::logic_error("BufferFile: frames out of order");
  const std::size_t at = static_cast<std::size_t>(chunk_used_), c = static_cast<std::size_t>(chunk_frames_);
  for (std::size_t i = 0; i < keys.instances; ++i) {
    std::memcpy(&t_[(i * c + at) * 3], keys.translation + i * 3, 12);
    std::memcpy(&r_[(i * c + at) * 4], keys.rotation + i * 4, 16);
    std::memcpy(&s_[(i * c + at) * 3], keys.scale + i * 3, 12);
  }
  if (++chunk_used_ == chunk_frames_) flush();
}

void BufferFile::flush() {
  if (chunk_used_ == 0) return;
  const std::size_t f = static_cast<std::size_t>(layout_.frames), c = static_cast<std::size_t>(chunk_frames_);
  const std::size_t used = static_cast<std::size_t>(chunk_used_), first = static_cast<std::size_t>(chunk_first_);
  for (std::size_t i = 0; i < layout_.instances; ++i) {
    pwrite_all(&t_[i * c * 3], used * 12, layout_.translation + (i * f + first) * 12);
    pwrite_all(&r_[i * c * 4], used * 16, layout_.rotation + (i * f + first) * 16);
    pwrite_all(&s_[i * c * 3], used * 12, layout_.scale + (i * f + first) * 12);
  }
  chunk_first_ += chunk_used_;
  chunk_used_ = 0;
}

void BufferFile::finish() {
  flush();
  if (layout_.animated && chunk_first_ != layout_.frames) throw std::logic_error("BufferFile: frames missing");
  // The last block may end before the buffer does (alignment): the size is the layout's.
  if (::ftruncate(fd_, static_cast<off_t>(layout_.total)) != 0) fail_output(name_, std::strerror(errno));
}

}  // namespace lp::gltf_detail
