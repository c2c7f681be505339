// Writing the scene: tinygltf serializes the JSON, we own the files and the buffer. The buffer's
// bytes live in a file from the start (gltf_buffer.h) and are copied into the .glb's BIN chunk,
// base64-encoded into a .gltf's data URI, or renamed into the .bin, in blocks: the track is never
// in memory. Every write is checked (tinygltf's own file writers ignore write errors, so a full
// disk would leave a truncated file that looks done) before a temporary is renamed into place.
#include <fcntl.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "framework/core/error.h"
#include "framework/core/output_file.h"
#include "framework/export/gltf_export.h"
#include "framework/export/gltf_model.h"

namespace lp {

namespace fs = std::filesystem;

namespace {

std::string percent_encode(const std::string& name) {
  static const char* hex = "0123456789ABCDEF";
  std::string out;
  for (unsigned char c : name) {
    if (std::isalnum(c) || c == '-' || c == '.' || c == '_' || c == '~') {
      out += static_cast<char>(c);
    } else {
      out += '%';
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  return out;
}

// Sequential writes to a file, every one checked; OutputErrors name the scene the user asked for.
class Sink {
 public:
  Sink(const fs::path& path, std::string name) : name_(std::move(name)) {
    fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd_ < 0) fail_output(name_, std::strerror(errno));
  }
  ~Sink() {
    if (fd_ >= 0) ::close(fd_);
  }
  void write(const void* data, std::size_t bytes) {
    const auto* p = static_cast<const char*>(data);
    while (bytes > 0) {
      const ssize_t n = ::write(fd_, p, bytes);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) fail_output(name_, std::strerror(n < 0 ? errno : ENOSPC));
      p += n;
      bytes -= static_cast<std::size_t>(n);
      written_ += static_cast<std::uintmax_t>(n);
    }
  }
  void write(const std::string& s) { write(s.data(), s.size()); }
  void close() {
    if (::close(fd_) != 0) fail_output(name_, std::strerror(errno));
    fd_ = -1;
  }
  std::uintmax_t written() const { return written_; }

 private:
  std::string name_;
  int fd_ = -1;
  std::uintmax_t written_ = 0;
};

// Reads `bytes` bytes of `fd` from its start, in blocks, handing each to `use`.
template <class Use>
void read_blocks(int fd, std::size_t bytes, const std::string& name, Use&& use) {
  std::vector<unsigned char> block(std::size_t{1} << 20);
  std::size_t at = 0;
  while (at < bytes) {
    const std::size_t want = std::min(block.size() - block.size() % 3, bytes - at);  // whole base64 groups
    const ssize_t n = ::pread(fd, block.data(), want, static_cast<off_t>(at));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail_output(name, n < 0 ? std::strerror(errno) : "the scene's buffer file ended early");
    if (static_cast<std::size_t>(n) != want) fail_output(name, "short read of the scene's buffer file");
    use(block.data(), want);
    at += want;
  }
}

std::string base64_encode(const unsigned char* p, std::size_t n) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((n + 2) / 3 * 4);
  for (std::size_t i = 0; i < n; i += 3) {
    const unsigned v = (p[i] << 16) | ((i + 1 < n ? p[i + 1] : 0) << 8) | (i + 2 < n ? p[i + 2] : 0);
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += i + 1 < n ? table[(v >> 6) & 63] : '=';
    out += i + 2 < n ? table[v & 63] : '=';
  }
  return out;
}

std::string scene_json(const tinygltf::Model& model, bool pretty) {
  std::ostringstream s;
  tinygltf::TinyGLTF gltf;
  if (!gltf.WriteGltfSceneToStream(&model, s, pretty, false))
    throw std::runtime_error("tinygltf could not serialize the scene");
  return s.str();
}

// The scene's JSON around its one buffer entry, which goes before the root object's closing
// brace: head = ...,"buffers":[{"byteLength":N + `entry_open`; the caller writes the rest of the
// entry (a uri's value), then tail. A scene of no bytes has no buffer: head is all of it.
struct SplitJson {
  std::string head, tail;
};
SplitJson split_json(const tinygltf::Model& model, bool pretty, std::size_t bytes, const std::string& entry_open) {
  std::string text = scene_json(model, pretty);
  if (bytes == 0) return {std::move(text), ""};
  const auto close = text.find_last_of('}');
  if (close == std::string::npos) throw std::runtime_error("tinygltf wrote no JSON object");
  return {text.substr(0, close) + ",\"buffers\":[{\"byteLength\":" + std::to_string(bytes) + entry_open,
          text.substr(close)};
}

void put_le32(std::string& s, std::uint32_t v) {
  for (int k = 0; k < 4; ++k) s += static_cast<char>((v >> (8 * k)) & 0xff);
}

std::uintmax_t write_glb(const tinygltf::Model& model, int buffer_fd, std::size_t bytes, const fs::path& out) {
  const std::string name = out.string();
  const SplitJson j = split_json(model, false, bytes, "");
  std::string json = j.head + (bytes > 0 ? "}]" : "") + j.tail;
  while (json.size() % 4) json += ' ';  // the JSON chunk is padded with spaces
  const std::size_t bin = (bytes + 3) & ~std::size_t{3};
  const std::uint64_t total = 12 + 8 + json.size() + (bytes > 0 ? 8 + bin : 0);
  if (total > 0xffffffffu)
    fail_input(name, "the scene needs " + std::to_string(total >> 20) + " MiB, over GLB's 4 GiB");
  std::string header = "glTF";
  put_le32(header, 2);
  put_le32(header, static_cast<std::uint32_t>(total));
  put_le32(header, static_cast<std::uint32_t>(json.size()));
  header += "JSON";
  OutputFile file(out);
  Sink sink(file.temp_path(), name);
  sink.write(header);
  sink.write(json);
  if (bytes > 0) {
    std::string chunk;
    put_le32(chunk, static_cast<std::uint32_t>(bin));
    chunk += std::string("BIN\0", 4);
    sink.write(chunk);
    read_blocks(buffer_fd, bytes, name, [&](const unsigned char* p, std::size_t n) { sink.write(p, n); });
    sink.write(std::string(bin - bytes, '\0'));
  }
  sink.close();
  file.commit();
  return sink.written();
}

std::uintmax_t write_embedded(const tinygltf::Model& model, int buffer_fd, std::size_t bytes, const fs::path& out) {
  const std::string name = out.string();
  OutputFile file(out);
  Sink sink(file.temp_path(), name);
  const SplitJson j = split_json(model, true, bytes, ",\"uri\":\"data:application/octet-stream;base64,");
  sink.write(j.head);
  if (bytes > 0) {
    read_blocks(buffer_fd, bytes, name,
                [&](const unsigned char* p, std::size_t n) { sink.write(base64_encode(p, n)); });
    sink.write("\"}]");
  }
  sink.write(j.tail);
  sink.close();
  file.commit();
  return sink.written();
}

// The .bin is the buffer file itself, committed first: a .gltf never names a .bin that is not whole.
std::uintmax_t write_external(const tinygltf::Model& model, OutputFile& bin, std::size_t bytes, const fs::path& out) {
  const std::string uri = percent_encode(bin.target().filename().string());
  const SplitJson j = split_json(model, true, bytes, ",\"uri\":\"" + uri + "\"}]");
  if (bytes > 0) bin.commit();
  OutputFile file(out);
  Sink sink(file.temp_path(), out.string());
  sink.write(j.head + j.tail);
  sink.close();
  file.commit();
  return sink.written() + bytes;
}

}  // namespace

std::uintmax_t export_gltf_scene(const std::vector<ExportLayer>& layers, const SceneFrame& frame, const fs::path& out,
                                 GltfContainer container, const std::function<void(const FrameKeys&)>& on_frame,
                                 std::size_t max_key_bytes, GltfSceneInfo* info) {
  if (layers.empty()) throw std::invalid_argument("export_gltf_scene needs a layer");
  TrackSummary track = plan_track(layers, max_key_bytes);
  const gltf_detail::BufferLayout layout = gltf_detail::plan_buffer(layers, track);
  // The buffer's bytes go straight into the .bin's temporary when there is one, else into a
  // scratch file beside the output that is never committed (removed with the OutputFile).
  const fs::path bin = external_bin_path(out);
  fs::path scratch_target = out;
  scratch_target += ".buffer";
  OutputFile buffer(container == GltfContainer::GltfExternal ? bin : scratch_target);
  gltf_detail::BufferFile file(buffer.temp_path(), layout, track.fps,
                               container == GltfContainer::GltfExternal ? bin.string() : out.string());
  sample_poses(layers, frame, track, [&](const FrameKeys& keys) {
    file.add(keys);
    if (on_frame) on_frame(keys);
  });
  file.finish();
  const tinygltf::Model model = gltf_detail::build_model(layers, layout, track, frame);
  if (info) {
    info->nodes = model.nodes.size();
    info->meshes = model.meshes.size();
    info->materials = model.materials.size();
    info->accessors = model.accessors.size();
    info->buffer_bytes = layout.total;
    info->frames = track.frames;
    info->fps = track.fps;
  }
  switch (container) {
    case GltfContainer::Glb:
      return write_glb(model, file.fd(), layout.total, out);
    case GltfContainer::GltfEmbedded:
      return write_embedded(model, file.fd(), layout.total, out);
    case GltfContainer::GltfExternal:
      return write_external(model, buffer, layout.total, out);
  }
  throw std::logic_error("export_gltf_scene: unknown container");
}

}  // namespace lp
