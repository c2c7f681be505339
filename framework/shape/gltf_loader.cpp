#include "framework/shape/gltf_loader.h"

#include <fstream>
#include <system_error>

#include "framework/core/error.h"
#include "framework/shape/gltf_internal.h"

namespace lp {

namespace gltf_detail {

std::string read_file_capped(const std::filesystem::path& path, std::size_t cap, const std::string& where) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) fail_input(where, "file not found");
  if (std::filesystem::is_directory(status)) fail_input(where, "is a directory, expected a file");
  if (!std::filesystem::is_regular_file(status)) fail_input(where, "is not a regular file");
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) fail_input(where, "cannot read the file size: " + ec.message());
  if (size > cap) fail_input(where, std::to_string(size) + " bytes exceeds the limit of " + std::to_string(cap) + " bytes");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail_input(where, "cannot open the file");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(size));
  // The file may change under us; what was read is what counts, never more than the cap.
  bytes.resize(static_cast<std::size_t>(in.gcount()));
  if (in.bad()) fail_input(where, "read error");
  return bytes;
}

}  // namespace gltf_detail

GltfMesh load_gltf_bytes(const std::string& bytes, const std::string& name, const std::filesystem::path& base_dir,
                         const GltfLimits& limits) {
  const tinygltf::Model model = gltf_detail::parse_model(bytes, name, base_dir, limits);
  return gltf_detail::flatten_model(model, name, limits);
}

GltfMesh load_gltf(const std::filesystem::path& path, const GltfLimits& limits) {
  const std::string name = path.string();
  const std::string bytes = gltf_detail::read_file_capped(path, limits.max_file_bytes, name);
  std::filesystem::path base = path.parent_path();
  if (base.empty()) base = ".";
  return load_gltf_bytes(bytes, name, base, limits);
}

}  // namespace lp
