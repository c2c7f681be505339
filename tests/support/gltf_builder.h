#pragma once
// Assembles small glTF 2.0 assets in memory for tests and fuzz corpora: one binary buffer (buffer
// 0) plus the JSON, written out as .gltf with an external .bin, .gltf with a data URI, or .glb.
// The JSON stays open (`doc()`) so tests can break any field they like.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace lp::test {

// glTF enums, so tests read like the spec.
namespace gl {
constexpr int BYTE = 5120, UNSIGNED_BYTE = 5121, SHORT = 5122, UNSIGNED_SHORT = 5123, UNSIGNED_INT = 5125, FLOAT = 5126;
constexpr int POINTS = 0, LINES = 1, LINE_LOOP = 2, LINE_STRIP = 3, TRIANGLES = 4, TRIANGLE_STRIP = 5, TRIANGLE_FAN = 6;
}  // namespace gl

class GltfBuilder {
 public:
  GltfBuilder();

  // Appends bytes to buffer 0 at a 4-byte aligned offset, which is returned.
  std::size_t add_bytes(const void* data, std::size_t n);
  template <class T>
  std::size_t add_data(const std::vector<T>& v) {
    return add_bytes(v.data(), v.size() * sizeof(T));
  }

  int add_view(std::size_t offset, std::size_t length, std::size_t stride = 0);
  int add_accessor(int view, std::size_t byte_offset, int component_type, std::size_t count, const std::string& type,
                   bool normalized = false);

  // Data, view and accessor in one go.
  int add_positions(const std::vector<float>& xyz);
  int add_indices_u8(const std::vector<std::uint8_t>& v);
  int add_indices_u16(const std::vector<std::uint16_t>& v);
  int add_indices_u32(const std::vector<std::uint32_t>& v);

  // A mesh of one primitive; indices < 0 means non-indexed.
  int add_mesh(int position_accessor, int indices = -1, int mode = gl::TRIANGLES);
  // Adds a primitive to an existing mesh.
  void add_primitive(int mesh, int position_accessor, int indices = -1, int mode = gl::TRIANGLES);
  // A node; extra fields (matrix, translation, children...) go in `fields`.
  int add_node(int mesh, nlohmann::json fields = nlohmann::json::object());
  // A scene over these root nodes.
  int add_scene(const std::vector<int>& roots);

  nlohmann::json& doc() { return doc_; }
  std::string& bin() { return bin_; }

  // The JSON text with buffer 0 given by `uri` (external file name, or "" for the GLB BIN chunk).
  std::string gltf_text(const std::string& uri) const;
  std::string gltf_with_data_uri() const;
  std::string glb() const;

  // Writes <dir>/<stem>.gltf and <dir>/<stem>.bin; returns the .gltf path.
  std::filesystem::path write_gltf(const std::filesystem::path& dir, const std::string& stem) const;
  std::filesystem::path write_gltf_embedded(const std::filesystem::path& dir, const std::string& stem) const;
  std::filesystem::path write_glb(const std::filesystem::path& dir, const std::string& stem) const;

 private:
  nlohmann::json doc_;
  std::string bin_;
};

std::string base64_encode(const std::string& bytes);

// A GLB container around arbitrary JSON text and BIN bytes (for tests that break the JSON).
std::string make_glb(const std::string& json_text, const std::string& bin);

}  // namespace lp::test
