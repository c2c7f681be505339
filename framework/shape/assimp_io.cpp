// The file system assimp sees. Assimp opens files by the names it finds in a file (an OBJ's
// mtllib; some importers probe with Exists), so each name is checked here the way a glTF URI is:
// relative, no "..", below the shape's folder after symbolic links, a regular file, capped.
#include <algorithm>
#include <cctype>
#include <cstring>
#include <fstream>
#include <system_error>

#include <assimp/IOStream.hpp>

#include "framework/core/error.h"
#include "framework/core/input_file.h"
#include "framework/core/path_within.h"
#include "framework/shape/assimp_internal.h"

namespace lp::assimp_detail {

namespace fs = std::filesystem;

namespace {

// Appended, not "\"" + a temporary: GCC 12 warns -Wrestrict on that operator (GCC bug 105329).
std::string quoted(const std::string& s) { return std::string("\"").append(printable(s)).append("\""); }

// A read-only stream over bytes someone else keeps alive. Assimp's MemoryIOStream divides by
// the element size, which a hostile importer path could pass as 0.
class BytesStream : public Assimp::IOStream {
 public:
  explicit BytesStream(std::string_view bytes) : bytes_(bytes) {}
  std::size_t Read(void* out, std::size_t size, std::size_t count) override {
    if (size == 0 || count == 0) return 0;
    const std::size_t n = std::min(count, (bytes_.size() - pos_) / size);
    if (n > 0) std::memcpy(out, bytes_.data() + pos_, n * size);
    pos_ += n * size;
    return n;
  }
  std::size_t Write(const void*, std::size_t, std::size_t) override { return 0; }
  aiReturn Seek(std::size_t offset, aiOrigin origin) override {
    std::size_t to;
    if (origin == aiOrigin_SET) to = offset;
    else if (origin == aiOrigin_CUR) to = offset > bytes_.size() - pos_ ? bytes_.size() + 1 : pos_ + offset;
    else to = offset > bytes_.size() ? bytes_.size() + 1 : bytes_.size() - offset;
    if (to > bytes_.size()) return aiReturn_FAILURE;
    pos_ = to;
    return aiReturn_SUCCESS;
  }
  std::size_t Tell() const override { return pos_; }
  std::size_t FileSize() const override { return bytes_.size(); }
  void Flush() override {}

 private:
  std::string_view bytes_;
  std::size_t pos_ = 0;
};

}  // namespace

std::string lower_extension(const std::string& name) {
  std::string e = fs::path(name).extension().string();
  std::transform(e.begin(), e.end(), e.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

std::string read_regular_file(const fs::path& path, std::size_t cap, const std::string& where) {
  if (const std::string problem = input_problem(path, "a shape file"); !problem.empty()) fail_input(where, problem);
  std::error_code ec;
  if (!fs::is_regular_file(fs::status(path, ec))) fail_input(where, "is not a regular file");
  const auto size = fs::file_size(path, ec);
  if (ec) fail_input(where, "cannot read the file size: " + ec.message());
  if (size > cap)
    fail_input(where, std::to_string(size) + " bytes exceeds the limit of " + std::to_string(cap) +
                          " bytes (LIGHTPLAN_MEMORY_BUDGET, docs/limits.md)");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail_input(where, "cannot open the file");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  bytes.resize(static_cast<std::size_t>(in.gcount()));  // a file that shrank: what was read counts
  if (in.bad()) fail_input(where, "read error");
  return bytes;
}

ConfinedIO::ConfinedIO(std::string main_name, std::string_view main_bytes, fs::path root, std::size_t cap)
    : main_name_(std::move(main_name)), main_bytes_(main_bytes), cap_(cap) {
  std::error_code ec;
  root_ = fs::weakly_canonical(root.empty() ? fs::path(".") : root, ec);
  if (ec) fail_input(main_name_, "cannot resolve the shape's folder " + quoted(root.string()) + ": " + ec.message());
}

// Why a name from a file may not be followed, "" if it may; its relative path into `rel`.
static std::string name_problem(const std::string& file, fs::path* rel) {
  std::string f = file;
  std::replace(f.begin(), f.end(), '\\', '/');  // Windows exporters write "maps\leaf.mtl"
  for (unsigned char c : f)
    if (c < 0x20 || c == 0x7f) return "a control character in the name";
  const bool drive = f.size() >= 2 && std::isalpha(static_cast<unsigned char>(f[0])) && f[1] == ':';
  if (f.empty() || f[0] == '/' || drive) return "an absolute path (only files in the shape's folder are read)";
  for (std::size_t at = 0; at <= f.size();) {
    const std::size_t end = std::min(f.find('/', at), f.size());
    const std::string part = f.substr(at, end - at);
    if (part == "..") return "a \"..\" segment (only files in the shape's folder are read)";
    if (rel != nullptr && !part.empty() && part != ".") *rel /= part;
    at = end + 1;
  }
  return "";
}

std::string texture_problem(const std::string& path) {
  if (!path.empty() && path[0] == '*') return "";  // an embedded texture, by index
  const std::string why = name_problem(path, nullptr);
  return why.empty() ? why : "texture " + quoted(path) + ": " + why;
}

fs::path ConfinedIO::resolve(const std::string& file) const {
  auto refuse = [&](const std::string& why) {
    if (refusal_.empty()) refusal_ = "refers to " + quoted(file) + ": " + why;
    return fs::path();
  };
  fs::path rel;
  if (const std::string why = name_problem(file, &rel); !why.empty()) return refuse(why);
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(root_ / rel, ec);
  if (ec || !path_within(root_, p)) return refuse("resolves outside the shape's folder");
  const auto st = fs::status(p, ec);
  if (ec || !fs::exists(st)) return {};  // missing: the importer decides (an OBJ without its .mtl loads)
  if (!fs::is_regular_file(st)) return refuse("is not a regular file");
  const auto size = fs::file_size(p, ec);
  if (ec || size > cap_) return refuse("more than the limit of " + std::to_string(cap_) + " bytes");
  return p;
}

bool ConfinedIO::Exists(const char* file) const {
  if (file == nullptr) return false;
  if (main_name_ == file) return true;
  return !resolve(file).empty();
}

Assimp::IOStream* ConfinedIO::Open(const char* file, const char* mode) {
  if (file == nullptr || mode == nullptr || std::strchr(mode, 'w') || std::strchr(mode, 'a') || std::strchr(mode, '+'))
    return nullptr;
  if (main_name_ == file) return new BytesStream(main_bytes_);
  const fs::path p = resolve(file);
  if (p.empty()) return nullptr;
  try {
    held_.push_back(read_regular_file(p, cap_, file));
  } catch (const InputError& e) {
    if (refusal_.empty()) refusal_ = "refers to " + quoted(file) + ": " + e.what();
    return nullptr;
  }
  return new BytesStream(held_.back());
}

void ConfinedIO::Close(Assimp::IOStream* stream) { delete stream; }

}  // namespace lp::assimp_detail
