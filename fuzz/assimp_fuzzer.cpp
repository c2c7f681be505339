// FBX, OBJ, COLLADA, PLY, STL and 3DS through the project's loader entry (load_assimp_bytes: the
// size cap, the header and instancing prechecks, assimp behind the confined file system, the
// flattening and its limits), then make_shape on the mesh, as load_shape does. The first byte
// picks the format (fuzz/assimp_input.h). The base folder holds one material library, "a.mtl",
// so an OBJ's "mtllib a.mtl" is read through the confined file system; any other name must be
// refused or not found.
//
// Most inputs stop after the prechecks, run here: the import itself is a helper process
// (lightplan-import), whose start costs 430-570 ms under ASan, so going the whole way for every
// input left 18 s of CI fuzzing 27 inputs. One input in 16, chosen by its content so that a
// finding replays the same way, goes the whole way.
#include <cstdint>
#include <fstream>
#include <string_view>

#include "framework/render/shape_loader.h"
#include "framework/shape/assimp_internal.h"
#include "framework/shape/assimp_loader.h"
#include "fuzz/assimp_input.h"
#include "fuzz/fuzz_common.h"

namespace {

const std::filesystem::path& base_dir() {
  static const std::filesystem::path dir = [] {
    const auto d = lp::fuzz::scratch_dir() / "asset";
    std::filesystem::create_directories(d);
    std::ofstream(d / "a.mtl") << "newmtl m\nKd 1 1 1\nmap_Kd leaf.png\n";
    return d;
  }();
  return dir;
}

// FNV-1a: which inputs go the whole way.
std::uint32_t content_hash(std::string_view s) {
  std::uint32_t h = 2166136261u;
  for (unsigned char c : s) h = (h ^ c) * 16777619u;
  return h;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return lp::fuzz::run([&] {
    const auto [name, bytes] = lp::fuzz::assimp_input(lp::fuzz::bytes(data, size));
    lp::AssimpLimits limits;
    // Caps a user could set too; the defaults (96 MiB, 6 M triangles) only make inputs slower.
    limits.max_file_bytes = 1 << 20;
    limits.max_triangles = 100'000;
    limits.max_nodes = 10'000;
    limits.max_seconds = 5;  // within libFuzzer's -timeout=10
    if ((content_hash(bytes) & 15) != 0) {
      if (bytes.size() <= limits.max_file_bytes)
        lp::assimp_detail::precheck(bytes, name, lp::assimp_detail::lower_extension(name), limits);
      return;
    }
    lp::AssimpMesh a = lp::load_assimp_bytes(bytes, name, base_dir(), limits);
    for (const auto& t : a.mesh.triangles)
      for (auto i : t)
        if (i >= a.mesh.positions.size()) lp::fuzz::unexpected_exception("bad mesh", "triangle index out of range");
    (void)lp::make_shape(name, std::move(a.mesh));
  });
}
