// The Blender round trip of issue 28: one model exported by Blender 3.4 as GLB, FBX (Y up, and
// Z up with Y forward as 3ds Max writes it) and OBJ (tests/data/shapes/blender/make_shapes.py;
// the files are committed, so Blender does not run here). As shapes they must be the same:
// the same unit-sized mesh to float precision, and on a pattern of many placements the same z
// within one pixel's worth, 1/(w*h).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "framework/objective/mean_abs_difference.h"
#include "framework/render/shape_loader.h"
#include "tests/support/random_pattern.h"
#include "tests/support/test_support.h"

namespace lp {
namespace {

std::string blender_file(const std::string& name) {
  return (test::source_dir() / "tests/data/shapes/blender" / name).string();
}

void bounds(const Mesh& m, Eigen::Vector3d& lo, Eigen::Vector3d& hi) {
  lo = Eigen::Vector3d::Constant(1e300);
  hi = -lo;
  for (const auto& p : m.positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
}

// Placements of every size and rotation, all of the one shape.
Pattern placements(const std::string& spec, int w, int h) {
  Pattern p = test::random_pattern(w, h, 60, 8, 40, 28);
  p.shapes = {spec};
  for (auto& inst : p.instances) inst.shape = 0;
  return p;
}

TEST(AssimpBlender, SameShapeFromGlbFbxAndObj) {
  const ShapePtr glb = load_shape(blender_file("monkey.glb"));
  Eigen::Vector3d lo0, hi0;
  bounds(glb->mesh, lo0, hi0);
  for (const char* other : {"monkey.fbx", "monkey_zup.fbx", "monkey.obj"}) {
    SCOPED_TRACE(other);
    const ShapePtr s = load_shape(blender_file(other));
    EXPECT_EQ(s->mesh.triangles.size(), glb->mesh.triangles.size());
    Eigen::Vector3d lo, hi;
    bounds(s->mesh, lo, hi);
    EXPECT_LT((lo - lo0).norm(), 1e-5) << lo.transpose() << " vs " << lo0.transpose();
    EXPECT_LT((hi - hi0).norm(), 1e-5) << hi.transpose() << " vs " << hi0.transpose();
  }
}

TEST(AssimpBlender, SameZWithinOnePixel) {
  const int w = 160, h = 120;
  const Image guide = test::random_guide(w, h, 7);
  RasterScratch scratch;
  auto z_of = [&](const std::string& file) {
    const std::string spec = blender_file(file);
    const Pattern p = placements(spec, w, h);
    return mean_abs_difference(guide, render_mask(p, load_shapes(p.shapes), scratch));
  };
  const double z_glb = z_of("monkey.glb");
  for (const char* other : {"monkey.fbx", "monkey_zup.fbx", "monkey.obj"}) {
    EXPECT_LE(std::abs(z_of(other) - z_glb), 1.0 / (w * h)) << other << " against monkey.glb, z = " << z_glb;
  }
}

}  // namespace
}  // namespace lp
