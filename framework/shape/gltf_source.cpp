// From untrusted bytes to a tinygltf::Model. tinygltf itself is trusted with nothing it could get
// wrong on hostile input: we check the GLB container, parse the JSON ourselves (depth-limited),
// refuse every URI that could reach outside the asset's folder or a shell, drop the sections we
// never use (images, materials, animations: less of tinygltf's code runs on them), and hand
// tinygltf exactly the JSON we checked, re-serialized, so it cannot read it differently.
// Its file-system callbacks are ours: no path expansion (CVE-2022-3008 ran wordexp on URIs),
// no writing, and reading only the files the checked buffer URIs named.
#include <algorithm>
#include <bit>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <system_error>

#include <nlohmann/json.hpp>

#include "framework/core/error.h"
#include "framework/core/json_document.h"
#include "framework/shape/gltf_internal.h"

namespace lp::gltf_detail {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

static_assert(std::endian::native == std::endian::little, "GLB and glTF buffers are little-endian");

constexpr std::uint32_t kGlbMagic = 0x46546C67;  // "glTF"
constexpr std::uint32_t kChunkJson = 0x4E4F534A;
constexpr std::uint32_t kChunkBin = 0x004E4942;

std::string one_line(std::string s) {
  for (auto& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  while (!s.empty() && s.back() == ' ') s.pop_back();
  return s;
}

std::uint32_t read_u32(const std::string& b, std::size_t at) {
  std::uint32_t v;
  std::memcpy(&v, b.data() + at, 4);
  return v;
}

void put_u32(std::string& b, std::uint32_t v) { b.append(reinterpret_cast<const char*>(&v), 4); }

struct Container {
  bool glb = false;
  std::string json_text;
  std::string_view bin;  // the GLB BIN chunk, empty if none
};

Container split_container(const std::string& bytes, const std::string& name) {
  Container c;
  const bool glb_name = name.size() >= 4 && [&] {
    std::string ext = name.substr(name.size() - 4);
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char ch) { return std::tolower(ch); });
    return ext == ".glb";
  }();
  const bool glb_magic = bytes.size() >= 4 && read_u32(bytes, 0) == kGlbMagic;
  if (!glb_magic) {
    if (glb_name) fail_input(name, "not a GLB file (the first 4 bytes are not \"glTF\")");
    // Said here, before the JSON parser quotes the file's first bytes back (an image, a binary).
    const auto first = bytes.find_first_not_of(" \t\r\n");
    if (first == std::string::npos || bytes[first] != '{')
      fail_input(name, "not a glTF file (a .gltf holds JSON text starting with '{', a .glb starts with \"glTF\")");
    c.json_text = bytes;
    return c;
  }
  c.glb = true;
  if (bytes.size() < 20)
    fail_input(name,
               "GLB truncated: " + std::to_string(bytes.size()) + " bytes, a GLB header and JSON chunk header need 20");
  if (const auto v = read_u32(bytes, 4); v != 2) fail_input(name, "GLB version " + std::to_string(v) + ", expected 2");
  const std::uint64_t total = read_u32(bytes, 8);
  if (total != bytes.size())
    fail_input(name, "GLB header length " + std::to_string(total) + " does not match the file size " +
                         std::to_string(bytes.size()));
  std::uint64_t at = 12;
  int index = 0;
  while (at < total) {
    if (total - at < 8)
      fail_input(name, "GLB truncated: chunk " + std::to_string(index) + " header at byte " + std::to_string(at) +
                           " is incomplete");
    const std::uint64_t len = read_u32(bytes, at);
    const std::uint32_t type = read_u32(bytes, at + 4);
    if (len > total - at - 8)
      fail_input(name, "GLB truncated: chunk " + std::to_string(index) + " of " + std::to_string(len) +
                           " bytes at byte " + std::to_string(at) + " runs past the end of the file (" +
                           std::to_string(total) + " bytes)");
    const auto data = std::string_view(bytes).substr(at + 8, len);
    if (index == 0) {
      if (type != kChunkJson) fail_input(name, "GLB: the first chunk is not JSON");
      c.json_text = std::string(data);
      // The spec pads with spaces; some exporters pad with zeros, which JSON does not allow.
      while (!c.json_text.empty() && c.json_text.back() == '\0') c.json_text.pop_back();
    } else if (index == 1 && type == kChunkBin) {
      c.bin = data;
    } else if (type == kChunkJson || type == kChunkBin) {
      fail_input(name, "GLB: chunk " + std::to_string(index) + " is a second JSON or misplaced BIN chunk");
    }  // other chunk types are extensions' business: the spec says to skip them
    at += 8 + len;
    ++index;
  }
  if (index == 0) fail_input(name, "GLB has no JSON chunk");
  return c;
}

std::size_t base64_decoded_size(const std::string& payload, const std::string& where) {
  std::size_t pad = 0;
  for (std::size_t i = 0; i < payload.size(); ++i) {
    const unsigned char ch = payload[i];
    if (ch == '=') {
      ++pad;
    } else if (pad > 0 || !(std::isalnum(ch) || ch == '+' || ch == '/')) {
      fail_input(where, "data URI is not valid base64 (character " + std::to_string(i) + ")");
    }
  }
  if (payload.size() % 4 != 0 || pad > 2) fail_input(where, "data URI is not valid base64 (length or padding)");
  return payload.size() / 4 * 3 - pad;
}

struct FsContext {
  std::map<std::string, fs::path> files;  // the strings tinygltf will ask for -> checked path
  std::size_t cap = 0;
};

bool fs_exists(const std::string& path, void* user) {
  const auto& ctx = *static_cast<FsContext*>(user);
  return ctx.files.count(path) != 0;
}

std::string fs_expand(const std::string& path, void*) { return path; }

bool fs_read(std::vector<unsigned char>* out, std::string* err, const std::string& path, void* user) {
  const auto& ctx = *static_cast<FsContext*>(user);
  const auto it = ctx.files.find(path);
  if (it == ctx.files.end()) {
    if (err) *err = "not a file this asset may read";
    return false;
  }
  try {
    const std::string bytes = read_file_capped(it->second, ctx.cap, path);
    out->assign(bytes.begin(), bytes.end());
    return true;
  } catch (const InputError& e) {
    if (err) *err = e.what();
    return false;
  }
}

bool fs_write(std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
  if (err) *err = "writing is not allowed";
  return false;
}

bool ignore_image(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;
}

// The asset's version, and no extension the loader cannot read.
void check_asset(json& doc, const std::string& name) {
  const auto asset = doc.find("asset");
  if (asset == doc.end() || !asset->is_object() || !asset->contains("version") || !(*asset)["version"].is_string())
    fail_input(name, "/asset/version is missing (expected \"2.0\")");
  if (const std::string v = (*asset)["version"]; v.rfind("2.", 0) != 0)
    fail_input(name, "/asset/version = " + quoted(v) + ": expected 2.x");

  if (const auto req = doc.find("extensionsRequired"); req != doc.end() && req->is_array()) {
    for (const auto& e : *req) {
      if (!e.is_string()) continue;
      const std::string ext = e;
      if (ext == "KHR_draco_mesh_compression" || ext == "EXT_meshopt_compression" || ext == "KHR_meshopt_compression")
        fail_input(name,
                   "requires the extension " + ext + ": compressed geometry is not supported (export it uncompressed)");
    }
  }
}

// Checks URIs and buffer sizes, records the files tinygltf may read, and rewrites each buffer's
// byteLength to the size of its data (tinygltf insists on equality; the spec allows a longer file)
// so the declared lengths come back in `declared`.
void check_document(json& doc, const std::string& name, const fs::path& base_dir, const Container& c, FsContext& ctx,
                    std::vector<std::size_t>& declared) {
  if (!doc.is_object()) fail_input(name, "the JSON is not an object");
  check_asset(doc, name);

  const std::string base = base_dir.string();
  std::error_code ec;
  const fs::path root = fs::weakly_canonical(base_dir.empty() ? fs::path(".") : base_dir, ec);
  if (ec) fail_input(name, "cannot resolve the asset's folder " + quoted(base) + ": " + ec.message());

  if (const auto images = doc.find("images"); images != doc.end() && images->is_array()) {
    for (std::size_t i = 0; i < images->size(); ++i) {
      const auto& img = (*images)[i];
      if (!img.is_object() || !img.contains("uri") || !img["uri"].is_string()) continue;
      const std::string uri = img["uri"];
      if (!starts_with_ci(uri, "data:")) check_file_uri(uri, name + ": image " + std::to_string(i));
    }
  }

  auto buffers = doc.find("buffers");
  if (buffers == doc.end()) return;
  if (!buffers->is_array()) fail_input(name, "/buffers is not an array");
  for (std::size_t i = 0; i < buffers->size(); ++i) {
    auto& buf = (*buffers)[i];
    const std::string where = name + ": buffer " + std::to_string(i);
    if (!buf.is_object()) fail_input(where, "is not an object");
    const auto bl = buf.find("byteLength");
    if (bl == buf.end() || !bl->is_number_unsigned() || bl->get<std::uint64_t>() < 1)
      fail_input(where, "byteLength is missing or not a positive integer");
    const std::uint64_t length = *bl;
    std::uint64_t have = 0;
    std::string source;
    if (!buf.contains("uri")) {
      if (!c.glb || i != 0) fail_input(where, "has no uri (only buffer 0 of a .glb may use the BIN chunk)");
      have = c.bin.size();
      source = "the GLB BIN chunk";
    } else {
      if (!buf["uri"].is_string()) fail_input(where, "uri is not a string");
      const std::string uri = buf["uri"];
      if (starts_with_ci(uri, "data:")) {
        const std::string a = "data:application/octet-stream;base64,", b = "data:application/gltf-buffer;base64,";
        const std::size_t header = uri.rfind(a, 0) == 0 ? a.size() : uri.rfind(b, 0) == 0 ? b.size() : 0;
        if (header == 0)
          fail_input(where,
                     "unsupported data URI (expected base64 application/octet-stream or application/gltf-buffer)");
        have = base64_decoded_size(uri.substr(header), where);
        source = "its data URI";
      } else {
        check_file_uri(uri, where);
        const std::string decoded = uri_decode(uri);
        const fs::path resolved = fs::weakly_canonical(root / decoded, ec);
        if (ec || !is_inside(root, resolved))
          fail_input(where, "uri " + quoted(uri) + " resolves outside the asset's folder");
        const auto st = fs::status(resolved, ec);
        if (ec || !fs::exists(st))
          fail_input(where, "external file " + quoted(uri) + " not found in " + quoted(root.string()));
        if (!fs::is_regular_file(st)) fail_input(where, "external file " + quoted(uri) + " is not a regular file");
        have = fs::file_size(resolved, ec);
        if (ec) fail_input(where, "cannot read the size of " + quoted(uri));
        if (have > ctx.cap)
          fail_input(where,
                     "external file " + quoted(uri) + " exceeds the limit of " + std::to_string(ctx.cap) + " bytes");
        ctx.files[join_like_tinygltf(base, decoded)] = resolved;
        source = quoted(uri);
      }
    }
    if (length > have)
      fail_input(where, "byteLength " + std::to_string(length) + " exceeds the " + std::to_string(have) + " bytes of " +
                            source);
    declared.push_back(static_cast<std::size_t>(length));
    if (buf.contains("uri")) buf["byteLength"] = have;
  }
}

std::string rebuild_glb(const std::string& json_text, std::string_view bin) {
  std::string j = json_text;
  while (j.size() % 4) j += ' ';
  std::string b(bin);
  while (b.size() % 4) b += '\0';
  std::string out;
  const std::uint64_t total = 12 + 8 + j.size() + (b.empty() ? 0 : 8 + b.size());
  put_u32(out, kGlbMagic);
  put_u32(out, 2);
  put_u32(out, static_cast<std::uint32_t>(total));
  put_u32(out, static_cast<std::uint32_t>(j.size()));
  put_u32(out, kChunkJson);
  out += j;
  if (!b.empty()) {
    put_u32(out, static_cast<std::uint32_t>(b.size()));
    put_u32(out, kChunkBin);
    out += b;
  }
  return out;
}

}  // namespace

tinygltf::Model parse_model(const std::string& bytes, const std::string& name, const fs::path& base_dir,
                            const GltfLimits& limits) {
  if (bytes.empty()) fail_input(name, "empty file");
  if (bytes.size() > limits.max_file_bytes || bytes.size() > std::numeric_limits<std::uint32_t>::max() / 2)
    fail_input(name, std::to_string(bytes.size()) + " bytes exceeds the limit of " +
                         std::to_string(limits.max_file_bytes) + " bytes");
  const Container c = split_container(bytes, name);
  json doc = parse_json_text(c.json_text, name);
  FsContext ctx;
  ctx.cap = limits.max_file_bytes;
  std::vector<std::size_t> declared;
  check_document(doc, name, base_dir, c, ctx, declared);
  // Sections that cannot change the geometry: tinygltf need not parse (or load) them.
  for (const char* key : {"images", "textures", "samplers", "materials", "animations", "skins", "cameras"})
    doc.erase(key);
  const std::string text = doc.dump();

  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&ignore_image, nullptr);
  loader.SetFsCallbacks(tinygltf::FsCallbacks{&fs_exists, &fs_expand, &fs_read, &fs_write, &ctx});
  tinygltf::Model model;
  std::string err, warn;
  bool ok = false;
  try {
    if (c.glb) {
      const std::string glb = rebuild_glb(text, c.bin);
      ok = loader.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(glb.data()),
                                       static_cast<unsigned int>(glb.size()), base_dir.string());
    } else {
      ok = loader.LoadASCIIFromString(&model, &err, &warn, text.data(), static_cast<unsigned int>(text.size()),
                                      base_dir.string());
    }
  } catch (const std::bad_alloc&) {
    throw;
  } catch (const std::exception& e) {
    fail_input(name, "glTF: " + one_line(e.what()));
  }
  if (!ok) fail_input(name, "glTF: " + one_line(err.empty() ? "tinygltf refused the file" : err));
  if (model.buffers.size() != declared.size()) fail_input(name, "glTF: buffers were lost in parsing");
  for (std::size_t i = 0; i < declared.size(); ++i)
    if (model.buffers[i].data.size() > declared[i]) model.buffers[i].data.resize(declared[i]);
  return model;
}

}  // namespace lp::gltf_detail
