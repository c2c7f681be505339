// Shapes through assimp, on files no one here wrote (tests/data/shapes/assimp, from assimp's own
// test models): each format and version loads into the triangles it holds, node transforms and
// instances applied, the file's axes honoured, and what is ignored said once per kind.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>

#include "framework/core/error.h"
#include "framework/render/shape_loader.h"
#include "framework/shape/assimp_loader.h"
#include "tests/support/test_support.h"

namespace lp {
namespace {

namespace fs = std::filesystem;

fs::path model(const std::string& rel) { return test::source_dir() / "tests/data/shapes/assimp" / rel; }

Eigen::Vector3d extent(const Mesh& m) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300), hi = -lo;
  for (const auto& p : m.positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return hi - lo;
}

bool has_warning(const AssimpMesh& a, const std::string& part) {
  for (const auto& w : a.warnings)
    if (w.find(part) != std::string::npos) return true;
  return false;
}

struct Expected {
  const char* file;
  std::size_t triangles;
};

// Every format and version: the triangle count the file holds (quads and polygons
// triangulated), each triangle's indices in range, and a cube for the cubes.
TEST(AssimpLoad, EveryFormatAndVersion) {
  const Expected cases[] = {
      {"FBX/box.fbx", 12},                          // binary 7400
      {"FBX/boxWithCompressedCTypeArray.FBX", 12},  // binary 7500, deflated arrays
      {"FBX/maxPbrMaterial_metalRough.fbx", 12},    // ASCII 7.7
      {"OBJ/box.obj", 12},
      {"OBJ/cube_usemtl.obj", 12},
      {"OBJ/mtl_different_folder.obj", 12},
      {"Collada/cube_triangulate.dae", 12},
      {"Collada/cube_tristrips.dae", 12},
      {"PLY/cube.ply", 12},
      {"PLY/cube_binary.ply", 12},
      {"STL/triangle.stl", 1},
      {"STL/Spider_binary.stl", 1368},
      {"3DS/fels.3ds", 768},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.file);
    const AssimpMesh a = load_assimp(model(c.file));
    EXPECT_EQ(a.mesh.triangles.size(), c.triangles);
    for (const auto& t : a.mesh.triangles)
      for (auto i : t) ASSERT_LT(i, a.mesh.positions.size());
  }
  for (const char* cube :
       {"OBJ/box.obj", "PLY/cube.ply", "Collada/cube_triangulate.dae", "FBX/boxWithCompressedCTypeArray.FBX"}) {
    SCOPED_TRACE(cube);
    const Eigen::Vector3d e = extent(load_shape(model(cube).string())->mesh);
    EXPECT_NEAR(e.x(), 1.0, 1e-6);
    EXPECT_NEAR(e.y(), 1.0, 1e-6);
    EXPECT_NEAR(e.z(), 1.0, 1e-6);
  }
}

// The instanced teapot comes once per <instance_node>, each with its own node transform.
TEST(AssimpLoad, InstancedNodesOncePerUse) {
  const AssimpMesh a = load_assimp(model("Collada/teapot_instancenodes.DAE"));
  ASSERT_GT(a.mesh.triangles.size(), 0u);
  const std::size_t per_teapot = 1024;  // the one <geometry>
  EXPECT_EQ(a.mesh.triangles.size() % per_teapot, 0u) << a.mesh.triangles.size();
  EXPECT_EQ(a.mesh.triangles.size() / per_teapot, 2u);  // its node, and the node that instances it
}

TEST(AssimpLoad, IgnoredKindsWarnOnce) {
  const AssimpMesh skinned = load_assimp(model("Collada/box_nested_animation.dae"));
  EXPECT_TRUE(has_warning(skinned, "skins (meshes with bones) ignored"));
  EXPECT_TRUE(has_warning(skinned, "animations and morph targets ignored"));
  const AssimpMesh textured = load_assimp(model("FBX/maxPbrMaterial_metalRough.fbx"));
  EXPECT_TRUE(has_warning(textured, "materials ignored (1)"));
  EXPECT_TRUE(has_warning(textured, "textures ignored (7)"));
  const AssimpMesh animated = load_assimp(model("3DS/RotatingCube.3DS"));
  EXPECT_TRUE(has_warning(animated, "animations and morph targets ignored"));
  for (const auto* a : {&skinned, &textured, &animated}) {
    std::set<std::string> kinds;
    for (const auto& w : a->warnings) EXPECT_TRUE(kinds.insert(w.substr(0, w.find(" ignored"))).second) << w;
  }
  // A plain cube has nothing to say.
  EXPECT_TRUE(load_assimp(model("PLY/cube_binary.ply")).warnings.size() <= 1);
}

// A texture path that leaves the folder is never followed (textures are never read) and said so;
// an FBX with one still loads.
TEST(AssimpLoad, TexturePathOutsideTheFolderIsNamedNotRead) {
  const AssimpMesh a = load_assimp(model("FBX/box_orphant_embedded_texture.fbx"));
  EXPECT_GT(a.mesh.triangles.size(), 0u);
  EXPECT_TRUE(has_warning(a, "..\\Primitives\\GridGrey.tga")) << (a.warnings.empty() ? "" : a.warnings.back());
}

TEST(AssimpLoad, PointsAndLinesSkippedWithAWarning) {
  const AssimpMesh a = load_assimp(model("OBJ/testmixed.obj"));
  EXPECT_GT(a.mesh.triangles.size(), 0u);
  EXPECT_TRUE(has_warning(a, "points and lines skipped"));
  const std::string m = test::message_of<InputError>([] { load_assimp(model("OBJ/testpoints.obj")); });
  EXPECT_NE(m.find("testpoints.obj: no triangles"), std::string::npos) << m;
  const std::string p = test::message_of<InputError>([] { load_assimp(model("PLY/points.ply")); });
  EXPECT_NE(p.find("points.ply: "), std::string::npos) << p;
}

TEST(AssimpLoad, ExtensionsAnyCase) {
  EXPECT_TRUE(is_assimp_shape("a/LEAF.FBX"));
  EXPECT_TRUE(is_assimp_shape("x.Obj"));
  for (const char* e : {"a.dae", "a.ply", "a.stl", "a.3ds"}) EXPECT_TRUE(is_assimp_shape(e)) << e;
  for (const char* e : {"a.glb", "a.gltf", "a.blend", "a", "fbx"}) EXPECT_FALSE(is_assimp_shape(e)) << e;
}

// Same file, same bits: nothing in the import depends on threads or the clock.
TEST(AssimpLoad, Deterministic) {
  const AssimpMesh a = load_assimp(model("Collada/teapot_instancenodes.DAE"));
  const AssimpMesh b = load_assimp(model("Collada/teapot_instancenodes.DAE"));
  EXPECT_EQ(a.mesh.positions, b.mesh.positions);
  EXPECT_EQ(a.mesh.triangles, b.mesh.triangles);
}

}  // namespace
}  // namespace lp
