#include "framework/shape/gltf_loader.h"

#include <algorithm>
#include <fstream>
#include <system_error>

#include "framework/core/error.h"
#include "framework/core/input_file.h"
#include "framework/core/memory_budget.h"
#include "framework/shape/gltf_internal.h"

namespace lp {

std::size_t default_max_triangles() { return static_cast<std::size_t>(memory_budget() / kBytesPerTriangle); }
std::size_t default_max_gltf_bytes() {
  return static_cast<std::size_t>(std::min<std::uint64_t>(memory_budget() / 4, 512u << 20));
}

namespace gltf_detail {

std::string read_file_capped(const std::filesystem::path& path, std::size_t cap, const std::string& where) {
  if (const std::string problem = input_problem(path, "a .gltf or .glb file"); !problem.empty())
    fail_input(where, problem);
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::is_regular_file(status)) fail_input(where, "is not a regular file");
  const auto size = std::filesystem::file_size(path, ec);
  if (ec) fail_input(where, "cannot read the file size: " + ec.message());
  if (size > cap)
    fail_input(where, std::to_string(size) + " bytes exceeds the limit of " + std::to_string(cap) + " bytes");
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
  const Activity reading("reading the shape " + path.string());
  const std::string name = path.string();
  const std::string bytes = gltf_detail::read_file_capped(path, limits.max_file_bytes, name);
  std::filesystem::path base = path.parent_path();
  if (base.empty()) base = ".";
  return load_gltf_bytes(bytes, name, base, limits);
}

}  // namespace lp
