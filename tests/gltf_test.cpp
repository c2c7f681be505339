// glTF loading: geometry read right from every container and encoding, and hostile or broken
// files refused with a message that names the file and the offending thing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>

#include "framework/core/error.h"
#include "framework/shape/gltf_loader.h"
#include "tests/support/gltf_builder.h"
#include "tests/support/test_support.h"

namespace lp {
namespace {

namespace fs = std::filesystem;
using test::GltfBuilder;
using test::TempDir;
namespace gl = test::gl;
using Tri = std::array<Eigen::Vector3d, 3>;

std::vector<Tri> triangles_of(const Mesh& m) {
  std::vector<Tri> out;
  for (const auto& t : m.triangles) out.push_back({m.positions[t[0]], m.positions[t[1]], m.positions[t[2]]});
  return out;
}

void expect_same_triangles(const Mesh& a, const Mesh& b) {
  const auto ta = triangles_of(a), tb = triangles_of(b);
  ASSERT_EQ(ta.size(), tb.size());
  for (std::size_t i = 0; i < ta.size(); ++i)
    for (int k = 0; k < 3; ++k) EXPECT_TRUE(ta[i][k].isApprox(tb[i][k], 1e-12)) << "triangle " << i << " corner " << k;
}

void expect_near(const Eigen::Vector3d& got, const Eigen::Vector3d& want) {
  EXPECT_NEAR((got - want).norm(), 0.0, 1e-9) << "got " << got.transpose() << ", want " << want.transpose();
}

// Runs `f`, which must throw InputError whose message contains every one of `parts`.
template <class F>
std::string expect_input_error(F&& f, std::initializer_list<std::string> parts) {
  try {
    f();
  } catch (const InputError& e) {
    const std::string msg = e.what();
    for (const auto& p : parts) EXPECT_NE(msg.find(p), std::string::npos) << "message: " << msg << "\nmissing: " << p;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << "message is not one line: " << msg;
    return msg;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected InputError, got: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected InputError, nothing thrown";
  return {};
}

const std::vector<float> kQuad = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};

// The unit quad as two indexed triangles under one node.
GltfBuilder quad_builder() {
  GltfBuilder b;
  const int pos = b.add_positions(kQuad);
  const int idx = b.add_indices_u16({0, 1, 2, 0, 2, 3});
  b.add_node(b.add_mesh(pos, idx));
  return b;
}

TEST(GltfLoad, QuadFromExternalBin) {
  TempDir dir;
  const auto g = load_gltf(quad_builder().write_gltf(dir.path(), "quad"));
  ASSERT_EQ(g.mesh.triangles.size(), 2u);
  const auto t = triangles_of(g.mesh);
  expect_near(t[0][0], {0, 0, 0});
  expect_near(t[0][1], {1, 0, 0});
  expect_near(t[0][2], {1, 1, 0});
  expect_near(t[1][0], {0, 0, 0});
  expect_near(t[1][1], {1, 1, 0});
  expect_near(t[1][2], {0, 1, 0});
  EXPECT_TRUE(g.warnings.empty());
}

TEST(GltfLoad, GlbAndDataUriGiveTheSameMesh) {
  TempDir dir;
  const auto b = quad_builder();
  const auto ext = load_gltf(b.write_gltf(dir.path(), "a"));
  const auto glb = load_gltf(b.write_glb(dir.path(), "b"));
  const auto data = load_gltf(b.write_gltf_embedded(dir.path(), "c"));
  const auto mem = load_gltf_bytes(b.glb(), "mem.glb", dir.path());
  EXPECT_EQ(ext.mesh.triangles, glb.mesh.triangles);
  EXPECT_EQ(ext.mesh.positions, glb.mesh.positions);
  EXPECT_EQ(ext.mesh.triangles, data.mesh.triangles);
  EXPECT_EQ(ext.mesh.positions, data.mesh.positions);
  EXPECT_EQ(ext.mesh.positions, mem.mesh.positions);
}

TEST(GltfLoad, NodeHierarchyWorldTransform) {
  GltfBuilder b;
  const int mesh = b.add_mesh(b.add_positions({1, 0, 0, 0, 1, 0, 0, 0, 1}));
  const double s = std::sqrt(0.5);
  // Child: translation (1, 0, 0) as a column-major matrix.
  const int child = b.add_node(mesh, {{"matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 1, 0, 0, 1}}});
  // Parent: T (1, 2, 3) * R (90 degrees about z) * S (2): world = T R S * child.
  const int parent = b.add_node(
      -1, {{"translation", {1, 2, 3}}, {"rotation", {0, 0, s, s}}, {"scale", {2, 2, 2}}, {"children", {child}}});
  b.add_scene({parent});
  TempDir dir;
  const auto g = load_gltf(b.write_glb(dir.path(), "tree"));
  ASSERT_EQ(g.mesh.triangles.size(), 1u);
  const auto t = triangles_of(g.mesh)[0];
  expect_near(t[0], {1, 6, 3});   // (1,0,0) -> (2,0,0) -> (4,0,0) -> (0,4,0) -> (1,6,3)
  expect_near(t[1], {-1, 4, 3});  // (0,1,0) -> (1,1,0) -> (2,2,0) -> (-2,2,0) -> (-1,4,3)
  expect_near(t[2], {1, 4, 5});   // (0,0,1) -> (1,0,1) -> (2,0,2) -> (0,2,2) -> (1,4,5)
}

TEST(GltfLoad, IndexedAndNonIndexedAgree) {
  GltfBuilder flat;
  flat.add_node(flat.add_mesh(flat.add_positions({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 0, 0, 1, 1, 0, 0, 1, 0})));
  TempDir dir;
  expect_same_triangles(load_gltf(flat.write_gltf(dir.path(), "flat")).mesh,
                        load_gltf(quad_builder().write_gltf(dir.path(), "indexed")).mesh);
}

TEST(GltfLoad, IndexComponentTypes) {
  TempDir dir;
  const Mesh ref = load_gltf(quad_builder().write_gltf(dir.path(), "ref")).mesh;
  GltfBuilder b8, b32;
  b8.add_node(b8.add_mesh(b8.add_positions(kQuad), b8.add_indices_u8({0, 1, 2, 0, 2, 3})));
  b32.add_node(b32.add_mesh(b32.add_positions(kQuad), b32.add_indices_u32({0, 1, 2, 0, 2, 3})));
  expect_same_triangles(load_gltf(b8.write_gltf(dir.path(), "u8")).mesh, ref);
  expect_same_triangles(load_gltf(b32.write_glb(dir.path(), "u32")).mesh, ref);
}

TEST(GltfLoad, StripsAndFans) {
  // Strip v0..v3: (0 1 2), (1 3 2) by the spec's alternating order.
  GltfBuilder strip;
  strip.add_node(strip.add_mesh(strip.add_positions(kQuad), -1, gl::TRIANGLE_STRIP));
  TempDir dir;
  const auto s = load_gltf(strip.write_gltf(dir.path(), "strip")).mesh;
  ASSERT_EQ(s.triangles.size(), 2u);
  EXPECT_EQ(s.triangles[0], (std::array<std::uint32_t, 3>{0, 1, 2}));
  EXPECT_EQ(s.triangles[1], (std::array<std::uint32_t, 3>{1, 3, 2}));

  // Fan over 5 indexed vertices: (1 2 0), (2 3 0), (3 4 0).
  GltfBuilder fan;
  const int pos = fan.add_positions({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, -1, 0, 0});
  fan.add_node(fan.add_mesh(pos, fan.add_indices_u8({0, 1, 2, 3, 4}), gl::TRIANGLE_FAN));
  const auto f = load_gltf(fan.write_gltf(dir.path(), "fan")).mesh;
  ASSERT_EQ(f.triangles.size(), 3u);
  EXPECT_EQ(f.triangles[0], (std::array<std::uint32_t, 3>{1, 2, 0}));
  EXPECT_EQ(f.triangles[1], (std::array<std::uint32_t, 3>{2, 3, 0}));
  EXPECT_EQ(f.triangles[2], (std::array<std::uint32_t, 3>{3, 4, 0}));
}

TEST(GltfLoad, NormalizedInt16Positions) {
  GltfBuilder b;
  const std::vector<std::int16_t> q = {32767, 0, -32768, -32767, 16384, 0, 0, 0, 32767};
  const int acc = b.add_accessor(b.add_view(b.add_data(q), q.size() * 2), 0, gl::SHORT, 3, "VEC3", true);
  b.add_node(b.add_mesh(acc));
  TempDir dir;
  const auto t = triangles_of(load_gltf(b.write_gltf(dir.path(), "q")).mesh)[0];
  expect_near(t[0], {1, 0, -1});  // -32768 clamps to -1
  expect_near(t[1], {-1, 16384.0 / 32767.0, 0});
  expect_near(t[2], {0, 0, 1});
}

TEST(GltfLoad, UnnormalizedUint8Positions) {
  GltfBuilder b;
  const std::vector<std::uint8_t> q = {0, 0, 0, 0, 200, 0, 0, 0, 0, 7, 0, 0};  // 4-byte stride per VEC3
  const int acc = b.add_accessor(b.add_view(b.add_data(q), q.size(), 4), 0, gl::UNSIGNED_BYTE, 3, "VEC3");
  b.add_node(b.add_mesh(acc));
  TempDir dir;
  const auto t = triangles_of(load_gltf(b.write_gltf(dir.path(), "u8pos")).mesh)[0];
  expect_near(t[0], {0, 0, 0});
  expect_near(t[1], {200, 0, 0});
  expect_near(t[2], {0, 7, 0});
}

TEST(GltfLoad, InterleavedByteStride) {
  // position, normal, position, normal...: stride 24, positions at offset 0.
  std::vector<float> data;
  for (int v = 0; v < 4; ++v) {
    for (int k = 0; k < 3; ++k) data.push_back(kQuad[3 * v + k]);
    for (float n : {0.f, 0.f, 1.f}) data.push_back(n);
  }
  GltfBuilder b;
  const int view = b.add_view(b.add_data(data), data.size() * 4, 24);
  const int pos = b.add_accessor(view, 0, gl::FLOAT, 4, "VEC3");
  b.add_accessor(view, 12, gl::FLOAT, 4, "VEC3");  // the normals, unused
  b.add_node(b.add_mesh(pos, b.add_indices_u16({0, 1, 2, 0, 2, 3})));
  TempDir dir;
  expect_same_triangles(load_gltf(b.write_glb(dir.path(), "interleaved")).mesh,
                        load_gltf(quad_builder().write_glb(dir.path(), "ref")).mesh);
}

TEST(GltfLoad, SparseAccessorOverridesValues) {
  GltfBuilder b;
  const int pos = b.add_positions({0, 0, 0, 9, 9, 9, 0, 1, 0});
  const std::vector<std::uint16_t> which = {1};
  const std::vector<float> value = {1, 0, 0};
  const int iv = b.add_view(b.add_data(which), 2), vv = b.add_view(b.add_data(value), 12);
  b.doc()["accessors"][pos]["sparse"] = {{"count", 1},
                                         {"indices", {{"bufferView", iv}, {"componentType", gl::UNSIGNED_SHORT}}},
                                         {"values", {{"bufferView", vv}}}};
  b.add_node(b.add_mesh(pos));
  TempDir dir;
  const auto t = triangles_of(load_gltf(b.write_gltf(dir.path(), "sparse")).mesh)[0];
  expect_near(t[1], {1, 0, 0});
}

TEST(GltfLoad, PointsAreSkippedWithAWarning) {
  GltfBuilder b = quad_builder();
  b.add_primitive(0, 0, -1, gl::POINTS);
  TempDir dir;
  const auto path = b.write_gltf(dir.path(), "mixed");
  const auto g = load_gltf(path);
  EXPECT_EQ(g.mesh.triangles.size(), 2u);
  ASSERT_EQ(g.warnings.size(), 1u);
  EXPECT_EQ(g.warnings[0], path.string() + ": mesh 0 primitive 1: POINTS skipped");
}

TEST(GltfLoad, PointsOnlyIsAnError) {
  GltfBuilder b;
  b.add_node(b.add_mesh(b.add_positions(kQuad), -1, gl::POINTS));
  TempDir dir;
  const auto path = b.write_gltf(dir.path(), "points");
  expect_input_error([&] { load_gltf(path); }, {path.string(), "no triangles"});
}

TEST(GltfLoad, DefaultSceneIsChosen) {
  GltfBuilder b;
  const int small = b.add_mesh(b.add_positions({0, 0, 0, 1, 0, 0, 0, 1, 0}));
  const int big = b.add_mesh(b.add_positions({0, 0, 0, 5, 0, 0, 0, 5, 0}));
  b.add_scene({b.add_node(small)});
  b.add_scene({b.add_node(big)});
  TempDir dir;
  // Without "scene", scene 0.
  EXPECT_NEAR(load_gltf(b.write_gltf(dir.path(), "s0")).mesh.positions[1].x(), 1.0, 1e-12);
  b.doc()["scene"] = 1;
  EXPECT_NEAR(load_gltf(b.write_gltf(dir.path(), "s1")).mesh.positions[1].x(), 5.0, 1e-12);
  // Without scenes, every root node: both meshes.
  b.doc().erase("scene");
  b.doc().erase("scenes");
  EXPECT_EQ(load_gltf(b.write_gltf(dir.path(), "none")).mesh.triangles.size(), 2u);
  // A default scene that does not exist.
  b.doc()["scenes"] = nlohmann::json::array({{{"nodes", {0}}}});
  b.doc()["scene"] = 3;
  expect_input_error([&] { load_gltf(b.write_gltf(dir.path(), "bad")); }, {"scene"});
}

TEST(GltfLoad, ExternalImagesAreIgnored) {
  GltfBuilder b = quad_builder();
  b.doc()["images"] = nlohmann::json::array({{{"uri", "texture.png"}}});
  TempDir dir;
  test::write_text(dir / "texture.png", "not a png");
  EXPECT_EQ(load_gltf(b.write_gltf(dir.path(), "textured")).mesh.triangles.size(), 2u);
}

// ---- bad input -----------------------------------------------------------------------------

TEST(GltfBad, MalformedJson) {
  TempDir dir;
  test::write_text(dir / "broken.gltf", "{ \"asset\": {\"version\": \"2.0\"}, \"nodes\": [ ");
  expect_input_error([&] { load_gltf(dir / "broken.gltf"); }, {"broken.gltf", "malformed JSON"});
}

TEST(GltfBad, EmptyFileAndDirectoryAndMissing) {
  TempDir dir;
  test::write_text(dir / "empty.gltf", "");
  expect_input_error([&] { load_gltf(dir / "empty.gltf"); }, {"empty.gltf", "empty"});
  fs::create_directory(dir / "folder.gltf");
  // Worded as every input's (framework/core/input_file.h, issue #18).
  expect_input_error([&] { load_gltf(dir / "folder.gltf"); },
                     {"folder.gltf", "is a folder, expected a .gltf or .glb file"});
  expect_input_error([&] { load_gltf(dir / "nope.gltf"); }, {"nope.gltf", "no such file"});
}

TEST(GltfBad, FileOverTheSizeLimit) {
  TempDir dir;
  const auto path = quad_builder().write_glb(dir.path(), "big");
  GltfLimits limits;
  limits.max_file_bytes = 64;
  expect_input_error([&] { load_gltf(path, limits); }, {"big.glb", "exceeds the limit"});
}

TEST(GltfBad, GlbWrongTotalLength) {
  std::string glb = quad_builder().glb();
  const std::uint32_t wrong = static_cast<std::uint32_t>(glb.size() + 4);
  std::memcpy(glb.data() + 8, &wrong, 4);
  expect_input_error([&] { load_gltf_bytes(glb, "len.glb", "."); }, {"len.glb", "GLB header length"});
}

TEST(GltfBad, GlbTruncated) {
  const std::string glb = quad_builder().glb();
  // Cut short: the header's length no longer matches.
  expect_input_error([&] { load_gltf_bytes(glb.substr(0, glb.size() - 10), "cut.glb", "."); },
                     {"cut.glb", "GLB header length"});
  // Header length patched to match, chunk length now runs past the end.
  std::string cut = glb.substr(0, glb.size() - 8);
  const auto n = static_cast<std::uint32_t>(cut.size());
  std::memcpy(cut.data() + 8, &n, 4);
  expect_input_error([&] { load_gltf_bytes(cut, "cut.glb", "."); }, {"cut.glb", "GLB truncated"});
  expect_input_error([&] { load_gltf_bytes(glb.substr(0, 14), "tiny.glb", "."); }, {"tiny.glb", "GLB truncated"});
  expect_input_error([&] { load_gltf_bytes("{\"asset\":{}}", "json.glb", "."); }, {"json.glb", "not a GLB"});
}

TEST(GltfBad, MissingExternalBin) {
  TempDir dir;
  const auto path = quad_builder().write_gltf(dir.path(), "lonely");
  fs::remove(dir / "lonely.bin");
  expect_input_error([&] { load_gltf(path); }, {"lonely.gltf", "buffer 0", "lonely.bin", "not found"});
}

TEST(GltfBad, BufferByteLengthLargerThanData) {
  TempDir dir;
  GltfBuilder b = quad_builder();
  test::write_text(dir / "short.bin", b.bin().substr(0, 8));
  test::write_text(dir / "short.gltf", b.gltf_text("short.bin"));
  expect_input_error([&] { load_gltf(dir / "short.gltf"); },
                     {"short.gltf", "buffer 0", "byteLength 60 exceeds the 8 bytes"});
  auto doc = nlohmann::json::parse(b.gltf_with_data_uri());
  doc["buffers"][0]["byteLength"] = 1000;
  expect_input_error([&] { load_gltf_bytes(doc.dump(), "d.gltf", dir.path()); },
                     {"d.gltf", "byteLength 1000", "data URI"});
}

TEST(GltfBad, AccessorOutsideItsBufferView) {
  GltfBuilder b;
  const std::vector<char> zeros(100, 0);
  const int view = b.add_view(b.add_data(zeros), 100);
  b.add_node(b.add_mesh(b.add_accessor(view, 96, gl::FLOAT, 10, "VEC3")));
  TempDir dir;
  expect_input_error([&] { load_gltf(b.write_gltf(dir.path(), "leaf")); },
                     {"leaf.gltf: accessor 0: byteOffset 96 + 12 x 10 elements exceeds buffer view 0 (100 bytes)"});
}

TEST(GltfBad, BufferViewOutsideBuffer) {
  GltfBuilder b = quad_builder();
  b.doc()["bufferViews"][0]["byteOffset"] = 40;
  TempDir dir;
  expect_input_error([&] { load_gltf(b.write_glb(dir.path(), "view")); },
                     {"view.glb", "buffer view 0: byteOffset 40 + byteLength 48 exceeds buffer 0 (60 bytes)"});
}

TEST(GltfBad, IndexOutOfRange) {
  GltfBuilder b;
  b.add_node(b.add_mesh(b.add_positions(kQuad), b.add_indices_u16({0, 1, 7})));
  TempDir dir;
  expect_input_error([&] { load_gltf(b.write_gltf(dir.path(), "idx")); },
                     {"idx.gltf", "mesh 0 primitive 0", "index 7", "vertex count 4"});
}

TEST(GltfBad, PositionOfTheWrongType) {
  GltfBuilder b = quad_builder();
  b.doc()["accessors"][0]["type"] = "VEC2";
  TempDir dir;
  expect_input_error([&] { load_gltf(b.write_gltf(dir.path(), "vec2")); },
                     {"vec2.gltf", "accessor 0", "POSITION must be VEC3, got VEC2"});
}

TEST(GltfBad, NonFinitePosition) {
  GltfBuilder b;
  b.add_node(b.add_mesh(b.add_positions({0, 0, 0, NAN, 0, 0, 0, 1, 0})));
  TempDir dir;
  expect_input_error([&] { load_gltf(b.write_gltf(dir.path(), "nan")); }, {"nan.gltf", "POSITION 1 is not finite"});
}

TEST(GltfBad, TooManyTriangles) {
  TempDir dir;
  GltfLimits limits;
  limits.max_triangles = 1;
  expect_input_error([&] { load_gltf(quad_builder().write_gltf(dir.path(), "many"), limits); },
                     {"many.gltf", "more than 1 triangles"});
}

TEST(GltfBad, NodeCycle) {
  GltfBuilder b = quad_builder();
  const int second = b.add_node(-1, {{"children", {0}}});
  b.doc()["nodes"][0]["children"] = {second};
  b.add_scene({0});
  TempDir dir;
  expect_input_error([&] { load_gltf(b.write_gltf(dir.path(), "cycle")); }, {"cycle.gltf", "node cycle"});
  b.doc().erase("scenes");  // no roots at all
  expect_input_error([&] { load_gltf(b.write_gltf(dir.path(), "cycle2")); }, {"cycle2.gltf", "node cycle"});
}

TEST(GltfBad, CompressedGeometryRefused) {
  GltfBuilder b = quad_builder();
  b.doc()["extensionsUsed"] = {"KHR_draco_mesh_compression"};
  b.doc()["extensionsRequired"] = {"KHR_draco_mesh_compression"};
  TempDir dir;
  expect_input_error([&] { load_gltf(b.write_gltf(dir.path(), "draco")); },
                     {"draco.gltf", "KHR_draco_mesh_compression"});
}

TEST(GltfBad, DeepJsonNesting) {
  TempDir dir;
  // Appended, not "literal" + std::string(...): GCC 12's -Warray-bounds false positive (bug 105329).
  std::string deep = "{\"asset\":{\"version\":\"2.0\"},\"extras\":";
  deep.append(100000, '[').append(100000, ']').append("}");
  expect_input_error([&] { load_gltf_bytes(deep, "deep.gltf", dir.path()); }, {"deep.gltf", "nested deeper"});
}

// ---- URIs that must never be followed ------------------------------------------------------

// The quad with buffer 0 named by `uri`, loaded from `dir`.
std::string load_with_uri(const fs::path& dir, const std::string& uri) {
  const GltfBuilder b = quad_builder();
  test::write_text(dir / "evil.gltf", b.gltf_text(uri));
  return expect_input_error([&] { load_gltf(dir / "evil.gltf"); }, {"evil.gltf", "buffer 0"});
}

TEST(GltfUri, DotDotRefused) {
  TempDir dir;
  fs::create_directory(dir / "sub");
  test::write_text(dir / "quad.bin", quad_builder().bin());
  const auto msg = load_with_uri(dir / "sub", "../quad.bin");
  EXPECT_NE(msg.find("\"../quad.bin\""), std::string::npos) << msg;
  EXPECT_NE(msg.find(".."), std::string::npos);
  EXPECT_NE(load_with_uri(dir / "sub", "%2e%2e/quad.bin").find("\"%2e%2e/quad.bin\" contains a \"..\" segment"),
            std::string::npos);
  EXPECT_NE(load_with_uri(dir / "sub", "a/%2E%2E/../quad.bin").find(".."), std::string::npos);
}

TEST(GltfUri, AbsolutePathRefused) {
  TempDir dir;
  test::write_text(dir / "quad.bin", quad_builder().bin());
  const std::string abs = (dir / "quad.bin").string();
  EXPECT_NE(load_with_uri(dir.path(), abs).find("absolute path"), std::string::npos);
  EXPECT_NE(load_with_uri(dir.path(), "%2F" + abs.substr(1)).find("absolute path"), std::string::npos);
}

TEST(GltfUri, ShellCharactersRefusedAndNeverRun) {
  TempDir dir;
  const fs::path marker = dir / "pwned";
  for (const std::string& uri :
       std::vector<std::string>{"$(touch " + marker.string() + ")", "`touch " + marker.string() + "`", "a;touch x",
                                "~/x.bin", "x|y", "%24(touch " + marker.string() + ")", "a\nb"}) {
    const auto msg = load_with_uri(dir.path(), uri);
    EXPECT_TRUE(msg.find("shell character") != std::string::npos || msg.find("control character") != std::string::npos)
        << msg;
    EXPECT_FALSE(fs::exists(marker)) << uri;
  }
  const auto msg = load_with_uri(dir.path(), "$(touch " + marker.string() + ")");
  EXPECT_NE(msg.find("uri \"$(touch " + marker.string() + ")\""), std::string::npos) << msg;
}

TEST(GltfUri, SchemesRefused) {
  TempDir dir;
  EXPECT_NE(load_with_uri(dir.path(), "http://example.com/quad.bin").find("scheme \"http:\""), std::string::npos);
  EXPECT_NE(load_with_uri(dir.path(), "file:///etc/passwd").find("scheme \"file:\""), std::string::npos);
  EXPECT_NE(load_with_uri(dir.path(), "data:text/html,hello").find("unsupported data URI"), std::string::npos);
}

TEST(GltfUri, SymlinkOutOfTheFolderRefused) {
  TempDir outside, dir;
  test::write_text(outside / "quad.bin", quad_builder().bin());
  fs::create_symlink(outside / "quad.bin", dir / "link.bin");
  EXPECT_NE(load_with_uri(dir.path(), "link.bin").find("resolves outside"), std::string::npos);
}

TEST(GltfUri, BadImageUriRefused) {
  GltfBuilder b = quad_builder();
  b.doc()["images"] = nlohmann::json::array({{{"uri", "../../etc/passwd"}}});
  TempDir dir;
  expect_input_error([&] { load_gltf(b.write_gltf(dir.path(), "img")); },
                     {"img.gltf", "image 0", "\"../../etc/passwd\""});
}

TEST(GltfUri, SubfolderAndEncodedNamesAllowed) {
  TempDir dir;
  fs::create_directory(dir / "data");
  GltfBuilder b = quad_builder();
  test::write_text(dir / "data" / "my quad.bin", b.bin());
  test::write_text(dir / "ok.gltf", b.gltf_text("data/my%20quad.bin"));
  EXPECT_EQ(load_gltf(dir / "ok.gltf").mesh.triangles.size(), 2u);
}

}  // namespace
}  // namespace lp
