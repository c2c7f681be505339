// The exact binary rasterizer against analytic areas and its own invariants.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "framework/core/rng.h"
#include "framework/objective/mean_abs_difference.h"
#include "framework/render/raster.h"
#include "framework/render/shape_loader.h"
#include "framework/shape/builtin_shapes.h"
#include "tests/support/random_pattern.h"

namespace lp {
namespace {

long covered(const Shape& shape, const Instance& inst, int w, int h) {
  RasterScratch s;
  std::vector<std::uint8_t> m(static_cast<std::size_t>(w) * h, 0);
  rasterize_instance(shape, inst, w, h, s, [&](int y, int x0, int x1) {
    for (int x = x0; x < x1; ++x) m[static_cast<std::size_t>(y) * w + x] = 1;
  });
  long n = 0;
  for (auto v : m) n += v;
  return n;
}

Instance at(double x, double y, double scale, double rx = 0, double ry = 0, double rz = 0) {
  Instance i;
  i.x = x;
  i.y = y;
  i.scale = scale;
  i.rotation = {rx, ry, rz};
  return i;
}

TEST(Raster, SquareCoversItsAreaExactlyWhenAligned) {
  auto sq = load_shape("builtin:square");
  // A 40-pixel square centred on a pixel corner covers exactly 40 x 40 pixel centres.
  EXPECT_EQ(covered(*sq, at(100, 100, 40), 200, 200), 1600);
  EXPECT_EQ(covered(*sq, at(100, 100, 7), 200, 200), 49);
}

TEST(Raster, ShapesMatchTheirAnalyticAreas) {
  // Pixel-centre sampling of a shape with perimeter P has an error of order P pixels in the worst
  // case but averages out over offsets; over 20 random offsets and rotations the mean must be
  // within 0.5% of the analytic area.
  const double s = 60.0;
  const double h = std::sqrt(3.0) / 2.0;
  struct Case {
    const char* spec;
    double area;  // in units of scale^2
  } cases[] = {
      {"builtin:square", 1.0},
      // The unit triangle is scaled so its largest bbox side (the base, 1) is 1: area h/2.
      {"builtin:triangle", h / 2.0},
      {"builtin:circle", 0.25 * kCircleSegments * std::sin(2 * std::numbers::pi / kCircleSegments) / 2.0},
  };
  for (const auto& c : cases) {
    auto shape = load_shape(c.spec);
    Stream rng(1, 0, 0, Purpose::Test);
    double mean = 0;
    for (int k = 0; k < 20; ++k)
      mean += covered(*shape, at(100 + rng.uniform(), 100 + rng.uniform(), s, 0, 0, rng.uniform(0, 360)), 200, 200);
    mean /= 20;
    EXPECT_NEAR(mean / (c.area * s * s), 1.0, 0.005) << c.spec;
  }
  // And the 96-gon is within 0.1% of the true circle.
  EXPECT_NEAR(cases[2].area / (std::numbers::pi * 0.25), 1.0, 1e-3);
}

TEST(Raster, TwoTrianglesSharingAnEdgeCoverEveryPixelOnce) {
  // A quad split along an arbitrary diagonal, at arbitrary positions, must cover each pixel of its
  // interior exactly once: count coverage, never take the union.
  Stream rng(7, 0, 0, Purpose::Test);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<Eigen::Vector2d> q(4);
    // A convex quad: four angles around a centre.
    const double cx = rng.uniform(20, 44), cy = rng.uniform(20, 44);
    double a0 = rng.uniform(0, 1.5);
    for (int k = 0; k < 4; ++k) {
      const double a = a0 + k * std::numbers::pi / 2 + rng.uniform(-0.4, 0.4);
      const double r = rng.uniform(5, 18);
      q[k] = {cx + r * std::cos(a), cy + r * std::sin(a)};
    }
    if (trial % 3 == 0) q[1] = {std::round(q[1].x()), std::round(q[1].y()) + 0.5};  // edges through pixel centres
    std::vector<int> count(64 * 64, 0);
    auto span = [&](int y, int x0, int x1) {
      for (int x = x0; x < x1; ++x) ++count[y * 64 + x];
    };
    auto to_pixels = [&](int y, double xa, double xb) { raster_detail::emit(y, xa, xb, 64, span); };
    raster_detail::fill_triangle(q[0], q[1], q[2], 64, to_pixels);
    raster_detail::fill_triangle(q[0], q[2], q[3], 64, to_pixels);
    for (int v : count) ASSERT_LE(v, 1) << "double coverage on the shared edge, trial " << trial;
    // Every pixel centre strictly inside the quad is covered (no cracks).
    for (int y = 0; y < 64; ++y)
      for (int x = 0; x < 64; ++x) {
        const Eigen::Vector2d p(x + 0.5, y + 0.5);
        bool inside = true;
        double sign = 0;
        for (int k = 0; k < 4; ++k) {
          const Eigen::Vector2d e = q[(k + 1) % 4] - q[k], d = p - q[k];
          const double c = e.x() * d.y() - e.y() * d.x();
          if (std::fabs(c) < 1e-9 * e.norm()) inside = false;  // on an edge: rule decides
          if (sign == 0) sign = c;
          if (c * sign < 0) inside = false;
        }
        if (inside) {
          ASSERT_EQ(count[y * 64 + x], 1) << "crack at " << x << "," << y << " trial " << trial;
        }
      }
  }
}

TEST(Raster, InPlaneRotationKeepsAreaAndTiltShrinksItByCosine) {
  auto sq = load_shape("builtin:square");
  const double s = 120;
  const long flat = covered(*sq, at(200, 200, s), 400, 400);
  EXPECT_EQ(flat, 14400);
  for (double rz : {10.0, 33.0, 45.0, 71.0})
    EXPECT_NEAR(covered(*sq, at(200.3, 199.8, s, 0, 0, rz), 400, 400) / double(flat), 1.0, 0.01);
  for (double theta : {20.0, 45.0, 60.0}) {
    const double expected = std::cos(theta * std::numbers::pi / 180.0);
    EXPECT_NEAR(covered(*sq, at(200, 200, s, theta, 0, 0), 400, 400) / double(flat), expected, 0.01)
        << "about x " << theta;
    EXPECT_NEAR(covered(*sq, at(200, 200, s, 0, theta, 0), 400, 400) / double(flat), expected, 0.01)
        << "about y " << theta;
  }
}

TEST(Raster, OutlineFillEqualsTriangleUnion) {
  // The outline shortcut must give exactly the pixels of the triangles, for every built-in shape.
  const ShapeSet shapes = test::builtin_shapes();
  for (const auto& shape : shapes) {
    ASSERT_FALSE(shape->outline.empty()) << shape->spec;
    ASSERT_FALSE(shape->convex_loop.empty()) << shape->spec;
  }
  const Pattern p = test::random_pattern(128, 128, 300, 3, 60, 11);
  RasterScratch s;
  for (const auto& inst : p.instances) {
    std::vector<std::uint8_t> a(128 * 128, 0), b(128 * 128, 0);
    rasterize_instance(*shapes[inst.shape], inst, 128, 128, s, [&](int y, int x0, int x1) {
      for (int x = x0; x < x1; ++x) a[y * 128 + x] ^= 1;
    });
    rasterize_triangles(*shapes[inst.shape], inst, 128, 128, s, [&](int y, int x0, int x1) {
      for (int x = x0; x < x1; ++x) b[y * 128 + x] += 1;
    });
    ASSERT_EQ(a, b) << shapes[inst.shape]->spec;
  }
}

TEST(Raster, ConcaveOutlineFillEqualsTriangleUnion) {
  // A five-pointed star: flat, simple, not convex, so the general even-odd outline fill is used.
  Mesh m;
  m.positions.push_back({0, 0, 0});
  for (int k = 0; k < 10; ++k) {
    const double a = k * std::numbers::pi / 5, r = k % 2 ? 0.4 : 1.0;
    m.positions.push_back({r * std::cos(a), r * std::sin(a), 0});
  }
  for (std::uint32_t k = 0; k < 10; ++k) m.triangles.push_back({0, 1 + k, 1 + (k + 1) % 10});
  auto star = make_shape("star", m);
  ASSERT_FALSE(star->outline.empty());
  ASSERT_TRUE(star->convex_loop.empty());
  const Pattern p = test::random_pattern(96, 96, 200, 3, 70, 12);
  RasterScratch s;
  for (const auto& inst : p.instances) {
    std::vector<std::uint8_t> a(96 * 96, 0), b(96 * 96, 0);
    rasterize_instance(*star, inst, 96, 96, s, [&](int y, int x0, int x1) {
      for (int x = x0; x < x1; ++x) a[y * 96 + x] ^= 1;
    });
    rasterize_triangles(*star, inst, 96, 96, s, [&](int y, int x0, int x1) {
      for (int x = x0; x < x1; ++x) b[y * 96 + x] += 1;
    });
    ASSERT_EQ(a, b);
  }
}

TEST(Raster, OverlappingFlatTrianglesFallBackToTriangleFill) {
  // Two overlapping quads in one flat mesh: even-odd would punch a hole where they overlap.
  Mesh m;
  m.positions = {{0, 0, 0}, {2, 0, 0}, {2, 2, 0}, {0, 2, 0}, {1, 1, 0}, {3, 1, 0}, {3, 3, 0}, {1, 3, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}, {4, 5, 6}, {4, 6, 7}};
  auto shape = make_shape("overlap", m);
  EXPECT_TRUE(shape->outline.empty());
  // Union of two 2x2 squares overlapping in 1x1, unit-sized to 3: 7/9 of the bbox.
  EXPECT_EQ(covered(*shape, at(150, 150, 90), 300, 300), 7 * 900);
}

TEST(Raster, FarOffAndDegenerateInstancesAreHarmless) {
  auto c = load_shape("builtin:circle");
  EXPECT_EQ(covered(*c, at(1e12, -1e12, 50), 64, 64), 0);
  EXPECT_EQ(covered(*c, at(32, 32, 1e9), 64, 64), 64 * 64);
  EXPECT_EQ(covered(*c, at(32, 32, 40, 90, 0, 0), 64, 64), 0);  // edge-on
  EXPECT_EQ(covered(*c, at(32, 32, 1e-6), 64, 64), 0);
}

}  // namespace
}  // namespace lp
