// Hostile and broken files through the assimp loader: each refused with one line that names the
// file and the reason, never a crash, a hang or a file read outside the shape's folder.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <vector>

#include "framework/core/error.h"
#include "framework/shape/assimp_loader.h"
#include "tests/support/test_support.h"

namespace lp {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

std::string model_bytes(const std::string& rel) {
  return test::read_text(test::source_dir() / "tests/data/shapes/assimp" / rel);
}

// Writes `bytes` as `name` in `dir` and expects load_assimp to refuse it with one line holding
// the file's name and `part`.
void expect_refused(const TempDir& dir, const std::string& name, const std::string& bytes, const std::string& part) {
  SCOPED_TRACE(name);
  const fs::path p = dir / name;
  test::write_text(p, bytes);
  const std::string m = test::message_of<InputError>([&] { load_assimp(p); });
  EXPECT_EQ(m.rfind(p.string() + ": ", 0), 0u) << m;
  EXPECT_NE(m.find(part), std::string::npos) << m;
  EXPECT_EQ(m.find('\n'), std::string::npos) << m;
}

const std::string kTriangleObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

std::string dae(const std::string& library, const std::string& scene) {
  return R"(<?xml version="1.0" encoding="utf-8"?>
<COLLADA xmlns="http://www.collada.org/2005/11/COLLADASchema" version="1.4.1"><asset><up_axis>Y_UP</up_axis></asset>
<library_geometries><geometry id="g"><mesh><source id="p"><float_array id="pa" count="9">0 0 0 1 0 0 0 1 0</float_array>
<technique_common><accessor source="#pa" count="3" stride="3"><param name="X" type="float"/><param name="Y" type="float"/>
<param name="Z" type="float"/></accessor></technique_common></source><vertices id="v"><input semantic="POSITION" source="#p"/>
</vertices><triangles count="1"><input semantic="VERTEX" source="#v" offset="0"/><p>0 1 2</p></triangles></mesh></geometry>
</library_geometries><library_nodes>)" +
         library + R"(</library_nodes><library_visual_scenes><visual_scene id="s">)" + scene +
         R"(</visual_scene></library_visual_scenes><scene><instance_visual_scene url="#s"/></scene></COLLADA>)";
}

TEST(AssimpBad, ZeroLengthEveryFormat) {
  TempDir dir;
  for (const char* ext : {".fbx", ".obj", ".dae", ".ply", ".stl", ".3ds"})
    expect_refused(dir, std::string("empty") + ext, "", "empty file");
}

TEST(AssimpBad, Truncated) {
  TempDir dir;
  expect_refused(dir, "t74.fbx", model_bytes("FBX/box.fbx").substr(0, 8000), "binary FBX: a record at byte");
  expect_refused(dir, "t75.fbx", model_bytes("FBX/boxWithCompressedCTypeArray.FBX").substr(0, 9000),
                 "binary FBX: a record at byte");
  expect_refused(dir, "head.fbx", model_bytes("FBX/box.fbx").substr(0, 20), "binary FBX truncated");
  expect_refused(dir, "t.stl", model_bytes("STL/Spider_binary.stl").substr(0, 30000),
                 "STL truncated: the header declares 1368 triangles");
  expect_refused(dir, "t.ply", model_bytes("PLY/cube_binary.ply").substr(0, 300), "cannot be read as ply");
  expect_refused(dir, "t.3ds", model_bytes("3DS/fels.3ds").substr(0, 5000), "cannot be read as 3ds");
  expect_refused(dir, "t.dae", model_bytes("Collada/cube_triangulate.dae").substr(0, 3000), "cannot be read as dae");
  expect_refused(dir, "t.obj", model_bytes("OBJ/box.obj").substr(0, 200), "cannot be read as obj");
}

TEST(AssimpBad, WrongExtensionAndTextFiles) {
  TempDir dir;
  expect_refused(dir, "stl.ply", model_bytes("STL/Spider_binary.stl"), "not a PLY file");
  expect_refused(dir, "ply.stl", model_bytes("PLY/cube.ply"), "not an STL file");
  expect_refused(dir, "ply.obj", model_bytes("PLY/cube.ply"), "cannot be read as obj");
  expect_refused(dir, "obj.dae", model_bytes("OBJ/box.obj"), "cannot be read as dae");
  expect_refused(dir, "png.3ds", test::read_text(test::source_dir() / "experiments/assets/strokes.png"),
                 "cannot be read as 3ds");
  expect_refused(dir, "glb.fbx", test::read_text(test::source_dir() / "tests/data/shapes/blender/monkey.glb"),
                 "cannot be read as fbx");
  expect_refused(dir, "note.fbx", "Hello, this is a note.\nNot a model.\n", "cannot be read as fbx");
  expect_refused(dir, "note.3ds", "Hello\n",
                 "note.3ds: cannot be read as 3ds");  // assimp's own words name the file as the user does
  const std::string m = test::message_of<InputError>([&] { load_assimp_bytes(kTriangleObj, "a.blend", dir.path()); });
  EXPECT_NE(m.find("a.blend: not a shape format read through assimp"), std::string::npos) << m;
}

TEST(AssimpBad, HugeDeclaredCounts) {
  TempDir dir;
  const std::string ply_head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  expect_refused(
      dir, "faces.ply",
      ply_head +
          "element face 2000000000\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n",
      "PLY header: element face declares 2000000000 elements, more than the file's");
  std::string stl(80, '\0');
  const std::uint32_t n = 2'000'000'000;
  stl.append(reinterpret_cast<const char*>(&n), 4).append(50, '\0');
  expect_refused(dir, "huge.stl", stl, "declares 2000000000 triangles");
  expect_refused(
      dir, "count.dae",
      [] {
        std::string d = dae("", R"(<node id="r"><instance_geometry url="#g"/></node>)");
        return d.replace(d.find("count=\"9\""), 9, "count=\"4000000000\"");
      }(),
      "<float_array count=\"4000000000\"> is more than the file's");
  expect_refused(dir, "array.fbx",
                 "; FBX 7.5.0 project file\nObjects: {\n Geometry: 1, \"g\", \"Mesh\" {\n  Vertices: *999999999 {\n   "
                 "a: 0,0,0\n  }\n }\n}\n",
                 "declares 999999999 elements");
  std::string deep = "; FBX 7.5.0 project file\n";
  for (int i = 0; i < 300000; ++i) deep += "A: {\n";
  deep += std::string(300000, '}');
  expect_refused(dir, "deep.fbx", deep, "FBX: scopes nested deeper than 32 levels");  // crashed assimp
  AssimpLimits small;
  small.max_triangles = 10;
  const std::string m = test::message_of<InputError>(
      [&] { load_assimp_bytes(model_bytes("PLY/cube.ply"), "cube.ply", dir.path(), small); });
  EXPECT_NE(m.find("cube.ply: more than 10 triangles (the limit"), std::string::npos) << m;
  small = {};
  small.max_file_bytes = 100;
  const std::string f = test::message_of<InputError>(
      [&] { load_assimp_bytes(model_bytes("PLY/cube.ply"), "cube.ply", dir.path(), small); });
  EXPECT_NE(f.find("cube.ply: 329 bytes exceeds the limit of 100 bytes"), std::string::npos) << f;
}

TEST(AssimpBad, CyclicAndExplodingNodeInstances) {
  TempDir dir;
  const std::string cyclic = "node instancing is cyclic";
  expect_refused(dir, "self.dae",
                 dae(R"(<node id="a"><instance_geometry url="#g"/><instance_node url="#a"/></node>)",
                     R"(<node id="r"><instance_node url="#a"/></node>)"),
                 cyclic);
  expect_refused(
      dir, "pair.dae",
      dae(R"(<node id="a"><instance_node url="#b"/></node><node id="b"><instance_geometry url="#g"/><instance_node url="#a"/></node>)",
          R"(<node id="r"><instance_node url="#a"/></node>)"),
      cyclic);
  expect_refused(
      dir, "ancestor.dae",
      dae("", R"(<node id="r"><node id="c"><instance_geometry url="#g"/><instance_node url="#r"/></node></node>)"),
      cyclic);
  std::string doubling;
  for (int i = 0; i < 40; ++i)
    doubling += "<node id=\"n" + std::to_string(i) + "\"><instance_node url=\"#n" + std::to_string(i + 1) +
                "\"/><instance_node url=\"#n" + std::to_string(i + 1) + "\"/></node>";
  doubling += R"(<node id="n40"><instance_geometry url="#g"/></node>)";
  expect_refused(dir, "bomb.dae", dae(doubling, R"(<node id="r"><instance_node url="#n0"/></node>)"),
                 "nodes with their instances are more than 1000000");
  std::string chain;
  for (int i = 0; i < 300; ++i)
    chain += "<node id=\"c" + std::to_string(i) + "\"><instance_node url=\"#c" + std::to_string(i + 1) + "\"/></node>";
  chain += R"(<node id="c300"><instance_geometry url="#g"/></node>)";
  expect_refused(dir, "chain.dae", dae(chain, R"(<node id="r"><instance_node url="#c0"/></node>)"),
                 "deeper than 256 levels");
  // The same node instanced twice, acyclic: both uses.
  const fs::path ok = dir / "ok.dae";
  test::write_text(
      ok,
      dae(R"(<node id="a"><instance_geometry url="#g"/></node>)",
          R"(<node id="r"><instance_node url="#a"/><node id="t"><translate>5 0 0</translate><instance_node url="#a"/></node></node>)"));
  const AssimpMesh a = load_assimp(ok);
  ASSERT_EQ(a.mesh.triangles.size(), 2u);
  // assimp lists a node's own children before its instances: either order, 5 apart.
  EXPECT_NEAR(std::abs(a.mesh.positions[a.mesh.triangles[1][1]].x() - a.mesh.positions[a.mesh.triangles[0][1]].x()),
              5.0, 1e-6);
}

// FBX parents by connections; assimp converted a model that is its own ancestor by recursion
// until the stack ran out (a crash with this file before the precheck).
TEST(AssimpBad, CyclicFbxModels) {
  TempDir dir;
  const std::string ascii = model_bytes("FBX/maxPbrMaterial_metalRough.fbx");
  const std::string root_link = "C: \"OO\",2187845653184,0";
  ASSERT_NE(ascii.find(root_link), std::string::npos);
  const std::string cyclic = "FBX: the model hierarchy is cyclic";
  std::string self = ascii;
  self.replace(self.find(root_link), root_link.size(), "C: \"OO\",2187845653184,2187845653184");
  expect_refused(dir, "self.fbx", self, cyclic);
  // Still under the root, and also each other's parent: the crashing case.
  std::string pair = ascii;
  pair.replace(pair.find(root_link), root_link.size(),
               root_link + "\n\tC: \"OO\",2187845653184,7\n\tC: \"OO\",7,2187845653184");
  pair.replace(pair.find("Objects:  {"), 11, "Objects:  {\n\tModel: 7, \"Model::loop\", \"Null\" {\n\t}");
  expect_refused(dir, "pair.fbx", pair, cyclic);
  // Binary: the Blender file's root model made the child of its own child, in place.
  std::string bin = test::read_text(test::source_dir() / "tests/data/shapes/blender/monkey.fbx");
  const std::string oo("S\x02\x00\x00\x00OOL", 8);
  std::vector<std::array<std::size_t, 3>> links;  // offset, child, parent
  for (std::size_t at = 0; (at = bin.find(oo, at)) != std::string::npos; at += oo.size()) {
    std::int64_t c, p;
    std::memcpy(&c, bin.data() + at + 8, 8);
    std::memcpy(&p, bin.data() + at + 17, 8);
    links.push_back({at, static_cast<std::size_t>(c), static_cast<std::size_t>(p)});
  }
  bool made = false;
  for (const auto& root : links)
    for (const auto& child : links)
      if (!made && root[2] == 0 && child[2] == root[1] &&
          std::any_of(links.begin(), links.end(), [&](const auto& l) { return l[2] == child[1]; })) {
        const std::int64_t id = static_cast<std::int64_t>(child[1]);
        std::memcpy(bin.data() + root[0] + 17, &id, 8);
        made = true;
      }
  ASSERT_TRUE(made);
  expect_refused(dir, "bin.fbx", bin, cyclic);
}

// Faults inside assimp itself (found by mutating its own test models): the importer's child
// process dies or is stopped, the parent says so in one line.
TEST(AssimpBad, CrashesAndHangsInsideAssimpAreOneLine) {
  TempDir dir;
  const fs::path found = test::source_dir() / "tests/data/fuzz/assimp";
  expect_refused(dir, "abort.fbx", test::read_text(found / "00210.fbx").substr(1),
                 "the importer crashed reading it (signal");
  const fs::path loop = dir / "loop.ply";
  test::write_text(loop, test::read_text(found / "00281.ply").substr(1));
  AssimpLimits quick;
  quick.max_seconds = 2;
  const std::string m = test::message_of<InputError>([&] { load_assimp(loop, quick); });
  EXPECT_NE(m.find("loop.ply: "), std::string::npos) << m;
  EXPECT_EQ(m.find('\n'), std::string::npos) << m;
}

TEST(AssimpBad, NonFiniteVertices) {
  TempDir dir;
  expect_refused(dir, "nan.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "vertex 0 is not finite");
  expect_refused(dir, "inf.obj", "v inf 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", "vertex 0 is not finite");
  expect_refused(dir, "nan.stl",
                 "solid x\nfacet normal 0 0 1\nouter loop\nvertex nan 0 0\nvertex 1 0 0\nvertex 0 1 "
                 "0\nendloop\nendfacet\nendsolid x\n",
                 "is not finite");
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  const float v[9] = {std::nanf(""), 0, 0, 1, 0, 0, 0, 1, 0};
  const std::int32_t idx[3] = {0, 1, 2};
  ply.append(reinterpret_cast<const char*>(v), sizeof v)
      .append(1, '\3')
      .append(reinterpret_cast<const char*>(idx), sizeof idx);
  expect_refused(dir, "nan.ply", ply, "vertex 0 is not finite");
}

}  // namespace
}  // namespace lp
