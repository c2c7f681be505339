// The density objective against brute force: both images blurred directly, then compared.
#include <gtest/gtest.h>

#include <cmath>

#include "framework/core/error.h"
#include "framework/core/rng.h"
#include "framework/objective/density.h"
#include "framework/render/shape_loader.h"
#include "framework/objective/difference_map.h"
#include "framework/objective/mean_abs_difference.h"
#include "framework/objective/objective_registry.h"
#include "tests/support/random_pattern.h"
#include "tests/support/test_shapes.h"

namespace lp {
namespace {

Pattern random_flat_pattern(int w, int h, int n, std::uint64_t seed, int shapes) {
  Pattern p;
  p.width = w;
  p.height = h;
  Stream rng(seed, 1, 0, Purpose::Test);
  for (int i = 0; i < n; ++i) {
    Instance in;
    in.x = rng.uniform(-5, w + 5);
    in.y = rng.uniform(-5, h + 5);
    in.scale = rng.uniform(2, 12);
    in.rotation = {rng.uniform(-40, 40), rng.uniform(-40, 40), rng.uniform(-180, 180)};
    in.shape = static_cast<int>(rng.below(static_cast<std::uint32_t>(shapes)));
    p.instances.push_back(in);
  }
  return p;
}

// A 2D convolution written out in full (no separation), zero outside the image.
std::vector<double> convolve(const std::vector<double>& img, int w, int h, const std::vector<double>& k1) {
  const int r = static_cast<int>(k1.size() / 2);
  std::vector<double> out(img.size(), 0.0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      double s = 0;
      for (int j = -r; j <= r; ++j)
        for (int i = -r; i <= r; ++i) {
          const int xx = x + i, yy = y + j;
          if (xx < 0 || yy < 0 || xx >= w || yy >= h) continue;
          s += k1[static_cast<std::size_t>(i + r)] * k1[static_cast<std::size_t>(j + r)] *
               img[static_cast<std::size_t>(yy) * w + xx];
        }
      out[static_cast<std::size_t>(y) * w + x] = s;
    }
  return out;
}

double brute_density(const Image& guide, const std::vector<std::uint8_t>& mask, const std::vector<double>& k1) {
  const int w = guide.width, h = guide.height;
  std::vector<double> g(guide.data.begin(), guide.data.end()), m(mask.begin(), mask.end());
  const auto tg = convolve(g, w, h, k1), tm = convolve(m, w, h, k1);
  double z = 0;
  for (std::size_t i = 0; i < tg.size(); ++i) z += std::fabs(tg[i] - tm[i]);
  return z / static_cast<double>(tg.size());
}

TEST(DensityObjective, TapsAreASymmetricGaussianSummingTo4096) {
  for (double sigma : {0.3, 1.0, 2.0, 5.5}) {
    const auto t = density_taps(sigma);
    const int r = static_cast<int>(t.size() / 2);
    EXPECT_EQ(r, std::max(1, static_cast<int>(std::ceil(3 * sigma))));
    std::int64_t sum = 0;
    for (auto v : t) sum += v;
    EXPECT_EQ(sum, kDensityTapSum);
    for (int i = 0; i < r; ++i)
      EXPECT_EQ(t[static_cast<std::size_t>(i)], t[t.size() - 1 - static_cast<std::size_t>(i)]);
    // Each tap within rounding of the normalised Gaussian.
    double norm = 0;
    for (int i = -r; i <= r; ++i) norm += std::exp(-0.5 * i * i / (sigma * sigma));
    for (int i = -r; i <= r; ++i)
      EXPECT_NEAR(t[static_cast<std::size_t>(i + r)] / 4096.0, std::exp(-0.5 * i * i / (sigma * sigma)) / norm,
                  2.0 / 4096)
          << sigma;
  }
}

TEST(DensityObjective, EqualsBlurringBothImagesDirectly) {
  const ShapeSet shapes = test::every_fill_path_shapes();
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const int w = 41 + static_cast<int>(seed) * 3, h = 33;
    const double sigma = 0.7 * static_cast<double>(seed);
    const Image guide = test::random_guide(w, h, seed);
    const Pattern p = random_flat_pattern(w, h, 25, seed, static_cast<int>(shapes.size()));
    const DensityObjective obj(guide, shapes, sigma);
    RasterScratch rs;
    const auto mask = render_mask(p, shapes, rs);
    // With the objective's own integer taps the two differ only by the guide's rounding to
    // 1/65535 and the target's to 2^-24.
    std::vector<double> taps;
    for (auto t : obj.taps()) taps.push_back(t / 4096.0);
    EXPECT_NEAR(obj.evaluate(p), brute_density(guide, mask, taps), 2e-5) << "seed " << seed;
    // With the continuous Gaussian: within the taps' rounding.
    std::vector<double> gauss;
    double norm = 0;
    const int r = static_cast<int>(obj.taps().size() / 2);
    for (int i = -r; i <= r; ++i) norm += std::exp(-0.5 * i * i / (sigma * sigma));
    for (int i = -r; i <= r; ++i) gauss.push_back(std::exp(-0.5 * i * i / (sigma * sigma)) / norm);
    EXPECT_NEAR(obj.evaluate(p), brute_density(guide, mask, gauss), 2e-3) << "seed " << seed;
  }
}

TEST(DensityObjective, PrefersGreyFilledAtItsDensityWhereMeanAbsLeavesItEmpty) {
  // A uniform 30% grey: mean_abs scores the empty pattern best (0.3 against 0.7 for full); the
  // blurred objective prefers a checkerboard-like scatter of small squares covering ~30%.
  const int w = 64, h = 64;
  const Image guide(w, h, 1, 0.3f);
  const ShapeSet shapes = load_shapes({"builtin:square"});
  Pattern empty;
  empty.width = w;
  empty.height = h;
  Pattern dither = empty;
  for (int y = 0; y < h; y += 4)
    for (int x = 0; x < w; x += 4) {
      if (((x / 4) * 7 + (y / 4) * 3) % 10 >= 3) continue;  // 3 of every 10 cells, scattered
      Instance in;
      in.x = x + 2.0;
      in.y = y + 2.0;
      in.scale = 4.0;
      dither.instances.push_back(in);
    }
  const MeanAbsDifference mean_abs(guide, shapes);
  const DensityObjective density(guide, shapes, 3.0);
  EXPECT_LT(mean_abs.evaluate(empty), mean_abs.evaluate(dither));
  EXPECT_LT(density.evaluate(dither), density.evaluate(empty));
  EXPECT_LT(density.evaluate(dither), 0.5 * density.evaluate(empty));
}

TEST(DensityObjective, CellIndicesAreTheBlurredResidualsMeans) {
  const ShapeSet shapes = test::every_fill_path_shapes();
  const int w = 48, h = 40;
  const Image guide = test::random_guide(w, h, 6);
  const Pattern p = random_flat_pattern(w, h, 20, 6, static_cast<int>(shapes.size()));
  const DensityObjective obj(guide, shapes, 1.5);
  const auto s = obj.make_scratch();
  CellIndices c;
  obj.cell_indices(p, 16, 1.0, *s, c);
  ASSERT_EQ(c.columns, 3);
  ASSERT_EQ(c.rows, 3);
  // Brute force: R = blurred guide - blurred render with the objective's taps, mean over a cell.
  RasterScratch rs;
  const auto mask = render_mask(p, shapes, rs);
  std::vector<double> taps;
  for (auto t : obj.taps()) taps.push_back(t / 4096.0);
  std::vector<double> g(guide.data.begin(), guide.data.end()), m(mask.begin(), mask.end());
  const auto tg = convolve(g, w, h, taps), tm = convolve(m, w, h, taps);
  for (int row = 0; row < 3; ++row)
    for (int col = 0; col < 3; ++col) {
      double sum = 0;
      int n = 0;
      for (int y = row * 16; y < std::min(h, row * 16 + 16); ++y)
        for (int x = col * 16; x < std::min(w, col * 16 + 16); ++x, ++n) sum += tg[y * w + x] - tm[y * w + x];
      EXPECT_NEAR(c.lattice[static_cast<std::size_t>(row * 3 + col)], sum / n, 1e-5);
    }
  EXPECT_EQ(c.instance.size(), p.instances.size());
}

TEST(ObjectiveRegistry, MakesByNameAndRefusesBadBlocks) {
  EXPECT_EQ(read_objective(Json::object(), "c.json", "/objective").type, "density");
  const ObjectiveConfig d = read_objective(Json::parse(R"({"type": "density", "sigma": 1.5})"), "c.json", "/objective");
  EXPECT_EQ(d.type, "density");
  const auto obj = make_objective(d, Image(8, 8, 1, 0.5f), load_shapes({"builtin:circle"}));
  EXPECT_EQ(obj->name(), "density");
  EXPECT_EQ(static_cast<const DensityObjective&>(*obj).sigma(), 1.5);
  // A blur whose radius passes the frame is refused when the render is known, naming the field.
  const ObjectiveConfig wide =
      read_objective(Json::parse(R"({"type": "density", "sigma": 3})"), "c.json", "/objective");
  try {
    make_objective(wide, Image(8, 6, 1, 0.5f), load_shapes({"builtin:circle"}));
    ADD_FAILURE() << "sigma 3 accepted for an 8x6 render";
  } catch (const InputError& e) {
    EXPECT_STREQ(
        e.what(),
        "c.json: /objective/sigma = 3: must be at most 2.6666666666666665 for a 8x6 render (its radius, 3 sigma, "
        "within the frame)");
  }
  EXPECT_NO_THROW(make_objective(wide, Image(9, 6, 1, 0.5f), load_shapes({"builtin:circle"})));
  auto message = [](const char* json) {
    try {
      read_objective(Json::parse(json), "c.json", "/objective");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message(R"({"type": "meanabs"})"),
            "c.json: /objective/type = \"meanabs\": unknown objective (expected one of: mean_abs, density, in_motion)");
  EXPECT_EQ(
      message(R"({"type": "density", "sigma": 0})"),
      "c.json: /objective/sigma = 0: must be in [0.25, 64] (pixels; at most a third of the render's longer side)");
  EXPECT_EQ(
      message(R"({"type": "density", "sigma": -1})"),
      "c.json: /objective/sigma = -1: must be in [0.25, 64] (pixels; at most a third of the render's longer side)");
  // Below 0.25 the taps round to the identity (1e-200 ran with z stuck at 1: issue 29).
  EXPECT_EQ(
      message(R"({"type": "density", "sigma": 1e-200})"),
      "c.json: /objective/sigma = 1e-200: must be in [0.25, 64] (pixels; at most a third of the render's longer side)");
  EXPECT_EQ(density_taps(0.25), (std::vector<std::int32_t>{1, 4094, 1}));
  EXPECT_NE(message(R"({"type": "mean_abs", "sigma": 2})").find("/objective/sigma"), std::string::npos);
  EXPECT_EQ(message(R"("mean_abs")"),
            "c.json: /objective = \"mean_abs\": must be an object {\"type\": \"density\", ...}");
}

}  // namespace
}  // namespace lp
