#pragma once
// Reading back what `lightplan export` wrote, as a client would: the whole model through
// tinygltf (for structure tests), and the scene's geometry through the project's own safe reader
// (load_gltf, which flattens every node's world transform) rendered through the file's camera
// with lightplan's rasterizer.
#include <cstdint>
#include <filesystem>
#include <vector>

#include <tiny_gltf.h>

namespace lp::test {

// Parses a .glb or .gltf (with its .bin) with tinygltf; paths are never expanded. Fails the test
// (throws) on any error.
tinygltf::Model read_gltf_model(const std::filesystem::path& path);

// The binary coverage mask of the scene at `path` seen through its orthographic camera, on a
// width x height raster: the camera's xmag/ymag span the raster, its node's X/Y is the centre.
std::vector<std::uint8_t> reproject_gltf(const std::filesystem::path& path, int width, int height);

// An accessor's float elements (tightly packed views only, which is what export writes).
std::vector<float> accessor_floats(const tinygltf::Model& m, int accessor);

}  // namespace lp::test
