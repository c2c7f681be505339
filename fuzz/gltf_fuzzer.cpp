// glTF 2.0 through the project's loader (load_gltf_bytes: GLB container check, depth check, URI
// checks, tinygltf with our file-system callbacks, accessor checks, flattening), then make_shape
// on the mesh it returns. Built twice: as "fuzz.gltf" (JSON, data URIs; the corpus also names
// external files) and as "fuzz.glb" (LP_GLTF_NAME). The base folder holds one external buffer,
// "buffer.bin" (64 bytes), so a URI naming it gets read through the callbacks; every other file
// URI must be refused or not found.
#include <fstream>

#include "framework/render/shape_loader.h"
#include "framework/shape/gltf_loader.h"
#include "fuzz/fuzz_common.h"

#ifndef LP_GLTF_NAME
#define LP_GLTF_NAME "fuzz.gltf"
#endif

namespace {

const std::filesystem::path& base_dir() {
  static const std::filesystem::path dir = [] {
    const auto d = lp::fuzz::scratch_dir() / "asset";
    std::filesystem::create_directories(d);
    std::ofstream out(d / "buffer.bin", std::ios::binary);
    // A unit triangle of floats (36 bytes) then u16 indices 0 1 2 and padding: 64 bytes.
    const float tri[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    out.write(reinterpret_cast<const char*>(tri), sizeof tri);
    const unsigned short idx[14] = {0, 1, 2};
    out.write(reinterpret_cast<const char*>(idx), sizeof idx);
    return d;
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return lp::fuzz::run([&] {
    lp::GltfLimits limits;
    // Caps a user could set too; the defaults (512 MiB, 10 M triangles) only make inputs slower.
    limits.max_file_bytes = 1 << 20;
    limits.max_triangles = 100'000;
    lp::GltfMesh g = lp::load_gltf_bytes(lp::fuzz::bytes(data, size), LP_GLTF_NAME, base_dir(), limits);
    for (const auto& t : g.mesh.triangles)
      for (auto i : t)
        if (i >= g.mesh.positions.size()) lp::fuzz::unexpected_exception("bad mesh", "triangle index out of range");
    (void)lp::make_shape(LP_GLTF_NAME, std::move(g.mesh));
  });
}
