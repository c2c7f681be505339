// Writing a built scene: tinygltf serializes the JSON, we write the files and the buffer. Its
// file writers ignore write errors (a full disk would leave a truncated file that looks done) and
// copy the buffer (a GLB's BIN chunk, a base64 data URI) whole, so every container is written
// here through OutputFiles, checked before the rename, the buffer a block at a time.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "framework/core/error.h"
#include "framework/core/json_document.h"
#include "framework/core/output_file.h"
#include "framework/export/gltf_export.h"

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

// The scene's JSON without its buffer (tinygltf would serialize the bytes, which are not all
// here), and the "buffers" member that goes in at `at`, just after the opening brace.
std::string json_without_buffers(tinygltf::Model& m, bool pretty, std::size_t& at) {
  std::vector<tinygltf::Buffer> buffers;
  buffers.swap(m.buffers);
  std::ostringstream ss;
  tinygltf::TinyGLTF gltf;
  const bool ok = gltf.WriteGltfSceneToStream(&m, ss, pretty, false);
  m.buffers.swap(buffers);
  if (!ok) throw std::runtime_error("tinygltf could not serialize the scene");
  std::string text = ss.str();
  at = text.find('{');
  if (at == std::string::npos) throw std::runtime_error("tinygltf wrote no JSON object");
  ++at;
  return text;
}

// Standard base64, fed in pieces: up to two bytes carried from one piece to the next.
class Base64 {
 public:
  explicit Base64(std::ostream& s) : s_(s) {}
  void add(const unsigned char* p, std::size_t n) {
    std::string out;
    out.reserve((n / 3 + 2) * 4);
    std::size_t i = 0;
    while (carry_n_ > 0 && carry_n_ < 3 && i < n) carry_[carry_n_++] = p[i++];
    if (carry_n_ == 3) quad(carry_, out), carry_n_ = 0;
    for (; i + 3 <= n; i += 3) quad(p + i, out);
    if (carry_n_ == 0)
      while (i < n) carry_[carry_n_++] = p[i++];
    s_.write(out.data(), static_cast<std::streamsize>(out.size()));
  }
  void finish() {
    if (carry_n_ == 0) return;
    unsigned char last[3] = {carry_[0], carry_n_ > 1 ? carry_[1] : static_cast<unsigned char>(0), 0};
    std::string out;
    quad(last, out);
    out.replace(out.size() - (3 - carry_n_), 3 - carry_n_, std::string(3 - carry_n_, '='));
    s_.write(out.data(), static_cast<std::streamsize>(out.size()));
    carry_n_ = 0;
  }

 private:
  static void quad(const unsigned char* b, std::string& out) {
    static const char* const a = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const unsigned v = (unsigned{b[0]} << 16) | (unsigned{b[1]} << 8) | b[2];
    out += a[v >> 18], out += a[(v >> 12) & 63], out += a[(v >> 6) & 63], out += a[v & 63];
  }
  std::ostream& s_;
  unsigned char carry_[3] = {0, 0, 0};
  int carry_n_ = 0;
};

// Opens the temporary of `file` for writing; runs `fill` on the stream; checks it was all written.
std::uintmax_t write_through(OutputFile& file, const std::function<void(std::ostream&)>& fill) {
  {
    errno = 0;
    std::ofstream s(file.temp_path(), std::ios::binary | std::ios::trunc);
    if (!s) fail_output(file.target().string(), errno_reason());
    fill(s);
    s.close();  // flushes: a full disk shows here
    if (!s) fail_output(file.target().string(), errno_reason());
  }
  return fs::file_size(file.temp_path());
}

void put_u32(std::ostream& s, std::uint32_t v) {
  const unsigned char b[4] = {static_cast<unsigned char>(v), static_cast<unsigned char>(v >> 8),
                              static_cast<unsigned char>(v >> 16), static_cast<unsigned char>(v >> 24)};
  s.write(reinterpret_cast<const char*>(b), 4);
}

}  // namespace

KeyFile::KeyFile(const fs::path& out, std::size_t instances, long long frames)
    : out_(out), instances_(instances), frames_(frames) {
  path_ = out;
  path_ += ".keys.tmp-" + std::to_string(::getpid());
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_EXCL | O_CLOEXEC, 0600);
  if (fd_ < 0) fail_output(out.string(), "cannot create " + path_.string() + " for the animation keys (" + errno_reason() + ")");
}

KeyFile::~KeyFile() {
  if (fd_ >= 0) ::close(fd_);
  ::unlink(path_.c_str());
}

void KeyFile::write(long long first, const PoseTrack& chunk) {
  const std::uint64_t n = instances_, f = static_cast<std::uint64_t>(frames_), kf = static_cast<std::uint64_t>(chunk.frames);
  if (chunk.instances != instances_ || first < 0 || first + chunk.frames > frames_)
    throw std::logic_error("KeyFile: a chunk outside the track");
  const struct { const std::vector<float>* keys; std::uint64_t width, base; } kinds[3] = {
      {&chunk.translation, 3, 0}, {&chunk.rotation, 4, n * f * 3}, {&chunk.scale, 3, n * f * 7}};
  for (const auto& kind : kinds)
    for (std::uint64_t i = 0; i < n; ++i) {
      // Instance i's keys for these frames: contiguous in the chunk and in the file.
      const char* from = reinterpret_cast<const char*>(kind.keys->data() + i * kf * kind.width);
      std::uint64_t left = kf * kind.width * 4;
      std::uint64_t at = (kind.base + (i * f + static_cast<std::uint64_t>(first)) * kind.width) * 4;
      while (left > 0) {
        const ssize_t w = ::pwrite(fd_, from, left, static_cast<off_t>(at));
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) fail_output(out_.string(), "cannot write the animation keys to " + path_.string() + " (" + errno_reason() + ")");
        from += w, at += static_cast<std::uint64_t>(w), left -= static_cast<std::uint64_t>(w);
      }
    }
}

void KeyFile::read_blocks(const std::function<void(const unsigned char*, std::size_t)>& block) const {
  std::vector<unsigned char> buf(std::size_t{1} << 20);
  for (std::uint64_t at = 0, total = bytes(); at < total;) {
    const ssize_t r = ::pread(fd_, buf.data(), static_cast<std::size_t>(std::min<std::uint64_t>(buf.size(), total - at)),
                              static_cast<off_t>(at));
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) fail_output(out_.string(), "cannot read back the animation keys from " + path_.string() + " (" + errno_reason() + ")");
    block(buf.data(), static_cast<std::size_t>(r));
    at += static_cast<std::uint64_t>(r);
  }
}

std::uintmax_t write_gltf_scene_streamed(tinygltf::Model& model, const fs::path& out, GltfContainer container,
                                         const GltfSceneInfo& info, const KeyFile* keys) {
  const std::uint64_t total = info.buffer_bytes;
  const std::vector<unsigned char> none;
  const std::vector<unsigned char>& held = model.buffers.empty() ? none : model.buffers[0].data;
  if (held.size() != info.keys_offset || total != info.keys_offset + (keys ? keys->bytes() : 0))
    throw std::logic_error("write_gltf_scene_streamed: the buffer and the keys do not add up to the scene's buffer");
  auto bytes = [&](const std::function<void(const unsigned char*, std::size_t)>& block) {
    if (!held.empty()) block(held.data(), held.size());
    if (keys) keys->read_blocks(block);
  };
  const bool binary = container == GltfContainer::Glb;
  std::size_t at = 0;
  std::string json = json_without_buffers(model, !binary, at);
  const std::string length = "{\"byteLength\":" + std::to_string(total);
  if (container == GltfContainer::Glb) {
    if (total > 0) json.insert(at, "\"buffers\":[" + length + "}],");
    json.append((4 - json.size() % 4) % 4, ' ');
    const std::uint64_t bin = total + (4 - total % 4) % 4;
    const std::uint64_t size = 12 + 8 + json.size() + (total > 0 ? 8 + bin : 0);
    if (size > 0xFFFFFFFFu) fail_input(out.string(), "the scene would be over 4 GiB, more than a .glb can hold (export fewer frames)");
    OutputFile file(out);
    const std::uintmax_t written = write_through(file, [&](std::ostream& s) {
      s.write("glTF", 4);
      put_u32(s, 2);
      put_u32(s, static_cast<std::uint32_t>(size));
      put_u32(s, static_cast<std::uint32_t>(json.size()));
      s.write("JSON", 4);
      s.write(json.data(), static_cast<std::streamsize>(json.size()));
      if (total == 0) return;
      put_u32(s, static_cast<std::uint32_t>(bin));
      s.write("BIN\0", 4);
      bytes([&](const unsigned char* p, std::size_t n) { s.write(reinterpret_cast<const char*>(p), static_cast<std::streamsize>(n)); });
      s.write("\0\0\0", static_cast<std::streamsize>(bin - total));
    });
    file.commit();
    return written;
  }
  if (container == GltfContainer::GltfEmbedded) {
    OutputFile file(out);
    const std::uintmax_t written = write_through(file, [&](std::ostream& s) {
      s.write(json.data(), static_cast<std::streamsize>(at));
      if (total > 0) {
        s << "\"buffers\":[" << length << ",\"uri\":\"data:application/octet-stream;base64,";
        Base64 b64(s);
        bytes([&](const unsigned char* p, std::size_t n) { b64.add(p, n); });
        b64.finish();
        s << "\"}],";
      }
      s.write(json.data() + at, static_cast<std::streamsize>(json.size() - at));
    });
    file.commit();
    return written;
  }
  // External: the .bin first, so a .gltf never names a .bin that is not whole.
  const fs::path bin_path = external_bin_path(out);
  std::uintmax_t written = 0;
  OutputFile bin(bin_path), gltf(out);
  if (total > 0) {
    written += write_through(bin, [&](std::ostream& s) {
      bytes([&](const unsigned char* p, std::size_t n) { s.write(reinterpret_cast<const char*>(p), static_cast<std::streamsize>(n)); });
    });
    const Json uri = percent_encode(bin_path.filename().string());
    json.insert(at, "\"buffers\":[" + length + ",\"uri\":" + uri.dump() + "}],");
  }
  written += write_through(gltf, [&](std::ostream& s) { s.write(json.data(), static_cast<std::streamsize>(json.size())); });
  if (total > 0) bin.commit();
  gltf.commit();
  return written;
}

std::uintmax_t write_gltf_scene(tinygltf::Model& model, const fs::path& out, GltfContainer container) {
  GltfSceneInfo info;
  info.buffer_bytes = info.keys_offset = model.buffers.empty() ? 0 : model.buffers[0].data.size();
  return write_gltf_scene_streamed(model, out, container, info, nullptr);
}

}  // namespace lp
