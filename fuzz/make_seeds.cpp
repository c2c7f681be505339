// Writes the binary seed corpora (guide images and glTF/GLB) for fuzz/make_corpus.py, which
// runs this program and writes the JSON seeds itself. Usage: lightplan_fuzz_seeds OUT_DIR
// (OUT_DIR/<target>/<seed> files). Seeds are small (a few hundred bytes to a few KB) and
// deterministic: the same program writes the same bytes.
#include <cmath>
#include <filesystem>
#include <iostream>

#include <OpenImageIO/imageio.h>

#include "tests/support/gltf_builder.h"
#include "tests/support/image_fixtures.h"
#include "tests/support/test_support.h"

namespace fs = std::filesystem;
using namespace lp::test;

namespace {

std::vector<float> ramp(int w, int h, int c) {
  std::vector<float> v(std::size_t(w) * h * c);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int k = 0; k < c; ++k) v[(std::size_t(y) * w + x) * c + k] = float((x * 7 + y * 3 + k * 5) % 16) / 15.0f;
  return v;
}

// Like tests/support's write_pixels (OIIO picks the writer by extension), with a fixed DateTime:
// TIFF and EXR writers otherwise stamp the current time, and the seeds would change every run.
void image(const fs::path& dir, const std::string& name, int w, int h, int c, OIIO::TypeDesc t, int orientation = 1) {
  fs::create_directories(dir);
  const std::string path = (dir / name).string();
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw std::runtime_error("no writer for " + path);
  OIIO::ImageSpec spec(w, h, c, t);
  spec.attribute("oiio:UnassociatedAlpha", 1);
  spec.attribute("DateTime", "2024:01:01 00:00:00");
  if (orientation != 1) spec.attribute("Orientation", orientation);
  const std::vector<float> pixels = ramp(w, h, c);
  if (!out->open(path, spec) || !out->write_image(OIIO::TypeFloat, pixels.data()) || !out->close())
    throw std::runtime_error(path + ": " + out->geterror());
}

void images(const fs::path& out) {
  const fs::path png = out / "guide_png", jpg = out / "guide_jpeg", tif = out / "guide_tiff", exr = out / "guide_exr";
  image(png, "grey8.png", 8, 6, 1, OIIO::TypeUInt8);
  image(png, "ga16.png", 5, 7, 2, OIIO::TypeUInt16);
  image(png, "rgb8.png", 6, 6, 3, OIIO::TypeUInt8);
  image(png, "rgba8.png", 4, 9, 4, OIIO::TypeUInt8);
  // Palette with transparency (OpenImageIO cannot write palette PNGs).
  write_bytes(png / "palette.png",
              make_png({4, 2, 8, 3}, {std::string("\0\1\2\1", 4), std::string("\2\1\0\0", 4)},
                       std::string("\0\0\0\x80\x80\x80\xff\xff\xff", 9), std::string("\xff\x80", 2)));
  write_bytes(png / "grey1bit.png", make_png({16, 2, 1, 0}, {std::string("\xa5\x5a", 2), std::string("\x0f\xf0", 2)}));
  image(jpg, "grey.jpg", 8, 8, 1, OIIO::TypeUInt8);
  image(jpg, "rgb.jpg", 16, 9, 3, OIIO::TypeUInt8);
  image(jpg, "rgb_rotated.jpg", 9, 5, 3, OIIO::TypeUInt8, 6);
  image(tif, "grey8.tif", 8, 6, 1, OIIO::TypeUInt8);
  image(tif, "rgba16.tif", 5, 4, 4, OIIO::TypeUInt16);
  image(tif, "rgbf.tif", 4, 4, 3, OIIO::TypeFloat);
  image(tif, "rotated.tif", 3, 5, 1, OIIO::TypeUInt8, 8);
  write_bytes(tif / "header_only.tif", make_tiff_header(4, 4, 1));
  image(exr, "yhalf.exr", 8, 6, 1, OIIO::TypeHalf);
  image(exr, "rgbahalf.exr", 5, 5, 4, OIIO::TypeHalf);
  image(exr, "rgbfloat.exr", 4, 3, 3, OIIO::TypeFloat);
}

void gltf(const fs::path& out) {
  const fs::path g = out / "gltf", b = out / "glb";
  fs::create_directories(g);
  fs::create_directories(b);
  {  // one triangle, non-indexed
    GltfBuilder m;
    m.add_node(m.add_mesh(m.add_positions({0, 0, 0, 1, 0, 0, 0, 1, 0})));
    m.add_scene({0});
    write_bytes(g / "triangle.gltf", m.gltf_with_data_uri());
    write_bytes(b / "triangle.glb", m.glb());
  }
  {  // a quad with u16 indices, a child node with a matrix, a second primitive as a strip
    GltfBuilder m;
    const int pos = m.add_positions({-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0});
    const int mesh = m.add_mesh(pos, m.add_indices_u16({0, 1, 2, 0, 2, 3}));
    m.add_primitive(mesh, pos, m.add_indices_u8({0, 1, 3, 2}), gl::TRIANGLE_STRIP);
    const int child = m.add_node(mesh, {{"matrix", {2, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0.5, 0, 0, 1}}});
    m.add_node(mesh, {{"children", {child}}, {"rotation", {0, 0, 0.7071068, 0.7071068}}, {"scale", {1, 2, 1}}});
    m.add_scene({1});
    write_bytes(g / "quad_nodes.gltf", m.gltf_with_data_uri());
    write_bytes(b / "quad_nodes.glb", m.glb());
  }
  {  // a fan with u32 indices, normalized short positions, a sparse accessor
    GltfBuilder m;
    const std::vector<std::int16_t> shorts = {0, 0, 0, 32767, 0, 0, 0, 32767, 0, -32767, 0, 0};
    const std::size_t at = m.add_data(shorts);
    const int view = m.add_view(at, shorts.size() * 2);
    const int acc = m.add_accessor(view, 0, gl::SHORT, 4, "VEC3", true);
    const std::vector<std::uint8_t> sparse_idx = {3};
    const std::vector<float> sparse_val = {-1, -1, 0};
    const std::size_t si = m.add_data(sparse_idx), sv = m.add_data(sparse_val);
    const int siv = m.add_view(si, 1), svv = m.add_view(sv, 12);
    m.doc()["accessors"][acc]["sparse"] = {{"count", 1},
                                           {"indices", {{"bufferView", siv}, {"componentType", gl::UNSIGNED_BYTE}}},
                                           {"values", {{"bufferView", svv}}}};
    m.add_node(m.add_mesh(acc, m.add_indices_u32({0, 1, 2, 3}), gl::TRIANGLE_FAN));
    write_bytes(g / "fan_sparse.gltf", m.gltf_with_data_uri());
    write_bytes(b / "fan_sparse.glb", m.glb());
  }
  {  // the external buffer the gltf target puts in its base folder (fuzz/gltf_fuzzer.cpp)
    GltfBuilder m;
    m.add_node(m.add_mesh(m.add_positions({0, 0, 0, 1, 0, 0, 0, 1, 0})));
    nlohmann::json doc = nlohmann::json::parse(m.gltf_text("buffer.bin"));
    doc["buffers"][0]["byteLength"] = 64;
    doc["bufferViews"][0]["byteLength"] = 36;
    doc["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", 36}, {"byteLength", 6}});
    doc["accessors"].push_back(
        {{"bufferView", 1}, {"componentType", gl::UNSIGNED_SHORT}, {"count", 3}, {"type", "SCALAR"}});
    doc["meshes"][0]["primitives"][0]["indices"] = 1;
    write_bytes(g / "external_buffer.gltf", doc.dump());
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: lightplan_fuzz_seeds OUT_DIR\n";
    return 2;
  }
  try {
    images(argv[1]);
    gltf(argv[1]);
  } catch (const std::exception& e) {
    std::cerr << "lightplan_fuzz_seeds: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
