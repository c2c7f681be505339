#include "tests/support/gltf_builder.h"

#include <cstring>

#include "tests/support/test_support.h"

namespace lp::test {

namespace {

void put_u32(std::string& s, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) s += static_cast<char>((v >> (8 * i)) & 0xff);
}

}  // namespace

std::string base64_encode(const std::string& bytes) {
  static const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const std::uint32_t v =
        (std::uint8_t(bytes[i]) << 16) | (std::uint8_t(bytes[i + 1]) << 8) | std::uint8_t(bytes[i + 2]);
    for (int k = 3; k >= 0; --k) out += table[(v >> (6 * k)) & 63];
  }
  if (i + 1 == bytes.size()) {
    const std::uint32_t v = std::uint8_t(bytes[i]) << 16;
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += "==";
  } else if (i + 2 == bytes.size()) {
    const std::uint32_t v = (std::uint8_t(bytes[i]) << 16) | (std::uint8_t(bytes[i + 1]) << 8);
    out += table[(v >> 18) & 63];
    out += table[(v >> 12) & 63];
    out += table[(v >> 6) & 63];
    out += '=';
  }
  return out;
}

std::string make_glb(const std::string& json_text, const std::string& bin) {
  std::string j = json_text;
  while (j.size() % 4) j += ' ';
  std::string b = bin;
  while (b.size() % 4) b += '\0';
  std::string out;
  put_u32(out, 0x46546C67);
  put_u32(out, 2);
  put_u32(out, static_cast<std::uint32_t>(12 + 8 + j.size() + (b.empty() ? 0 : 8 + b.size())));
  put_u32(out, static_cast<std::uint32_t>(j.size()));
  put_u32(out, 0x4E4F534A);
  out += j;
  if (!b.empty()) {
    put_u32(out, static_cast<std::uint32_t>(b.size()));
    put_u32(out, 0x004E4942);
    out += b;
  }
  return out;
}

GltfBuilder::GltfBuilder() {
  doc_ = {{"asset", {{"version", "2.0"}, {"generator", "lightplan tests"}}},
          {"bufferViews", nlohmann::json::array()},
          {"accessors", nlohmann::json::array()},
          {"meshes", nlohmann::json::array()},
          {"nodes", nlohmann::json::array()}};
}

std::size_t GltfBuilder::add_bytes(const void* data, std::size_t n) {
  while (bin_.size() % 4) bin_ += '\0';
  const std::size_t at = bin_.size();
  bin_.append(static_cast<const char*>(data), n);
  return at;
}

int GltfBuilder::add_view(std::size_t offset, std::size_t length, std::size_t stride) {
  nlohmann::json v = {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", length}};
  if (stride) v["byteStride"] = stride;
  doc_["bufferViews"].push_back(v);
  return static_cast<int>(doc_["bufferViews"].size() - 1);
}

int GltfBuilder::add_accessor(int view, std::size_t byte_offset, int component_type, std::size_t count,
                              const std::string& type, bool normalized) {
  nlohmann::json a = {{"byteOffset", byte_offset}, {"componentType", component_type}, {"count", count}, {"type", type}};
  if (view >= 0) a["bufferView"] = view;
  if (normalized) a["normalized"] = true;
  doc_["accessors"].push_back(a);
  return static_cast<int>(doc_["accessors"].size() - 1);
}

int GltfBuilder::add_positions(const std::vector<float>& xyz) {
  const std::size_t at = add_data(xyz);
  return add_accessor(add_view(at, xyz.size() * 4), 0, gl::FLOAT, xyz.size() / 3, "VEC3");
}

int GltfBuilder::add_indices_u8(const std::vector<std::uint8_t>& v) {
  return add_accessor(add_view(add_data(v), v.size()), 0, gl::UNSIGNED_BYTE, v.size(), "SCALAR");
}
int GltfBuilder::add_indices_u16(const std::vector<std::uint16_t>& v) {
  return add_accessor(add_view(add_data(v), v.size() * 2), 0, gl::UNSIGNED_SHORT, v.size(), "SCALAR");
}
int GltfBuilder::add_indices_u32(const std::vector<std::uint32_t>& v) {
  return add_accessor(add_view(add_data(v), v.size() * 4), 0, gl::UNSIGNED_INT, v.size(), "SCALAR");
}

int GltfBuilder::add_mesh(int position_accessor, int indices, int mode) {
  doc_["meshes"].push_back({{"primitives", nlohmann::json::array()}});
  const int m = static_cast<int>(doc_["meshes"].size() - 1);
  add_primitive(m, position_accessor, indices, mode);
  return m;
}

void GltfBuilder::add_primitive(int mesh, int position_accessor, int indices, int mode) {
  nlohmann::json p = {{"attributes", {{"POSITION", position_accessor}}}, {"mode", mode}};
  if (indices >= 0) p["indices"] = indices;
  doc_["meshes"][mesh]["primitives"].push_back(p);
}

int GltfBuilder::add_node(int mesh, nlohmann::json fields) {
  if (mesh >= 0) fields["mesh"] = mesh;
  doc_["nodes"].push_back(fields);
  return static_cast<int>(doc_["nodes"].size() - 1);
}

int GltfBuilder::add_scene(const std::vector<int>& roots) {
  doc_["scenes"].push_back({{"nodes", roots}});
  return static_cast<int>(doc_["scenes"].size() - 1);
}

std::string GltfBuilder::gltf_text(const std::string& uri) const {
  nlohmann::json d = doc_;
  if (!bin_.empty()) {
    nlohmann::json b = {{"byteLength", bin_.size()}};
    if (!uri.empty()) b["uri"] = uri;
    d["buffers"] = nlohmann::json::array({b});
  }
  return d.dump(1);
}

std::string GltfBuilder::gltf_with_data_uri() const {
  return gltf_text("data:application/octet-stream;base64," + base64_encode(bin_));
}

std::string GltfBuilder::glb() const { return make_glb(gltf_text(""), bin_); }

std::filesystem::path GltfBuilder::write_gltf(const std::filesystem::path& dir, const std::string& stem) const {
  write_text(dir / (stem + ".bin"), bin_);
  write_text(dir / (stem + ".gltf"), gltf_text(stem + ".bin"));
  return dir / (stem + ".gltf");
}

std::filesystem::path GltfBuilder::write_gltf_embedded(const std::filesystem::path& dir,
                                                       const std::string& stem) const {
  write_text(dir / (stem + ".gltf"), gltf_with_data_uri());
  return dir / (stem + ".gltf");
}

std::filesystem::path GltfBuilder::write_glb(const std::filesystem::path& dir, const std::string& stem) const {
  write_text(dir / (stem + ".glb"), glb());
  return dir / (stem + ".glb");
}

}  // namespace lp::test
