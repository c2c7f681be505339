// What animate reports of its frames is what the audience sees and what the optimizer scored:
// each frame's z under the run's objective (or the config's), and the visible motion, checked
// against the same poses made and scored here by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include <H5Cpp.h>

#include "app/jobs/animate_config.h"
#include "framework/animate/motion.h"
#include "framework/image/guide.h"
#include "framework/objective/mean_abs_difference.h"
#include "framework/objective/objective_registry.h"
#include "framework/pattern/pattern_io.h"
#include "framework/render/shape_loader.h"
#include "framework/track/run_pattern.h"
#include "tests/support/random_pattern.h"
#include "tests/support/test_support.h"

namespace lp {
namespace {

namespace fs = std::filesystem;

std::vector<double> read_dataset(const fs::path& file, const char* name) {
  H5::H5File h5(file.string(), H5F_ACC_RDONLY);
  H5::DataSet d = h5.openDataSet(name);
  hsize_t n = 0;
  d.getSpace().getSimpleExtentDims(&n);
  std::vector<double> v(n);
  if (n) d.read(v.data(), H5::PredType::NATIVE_DOUBLE);
  return v;
}

struct Expected {
  std::vector<double> z, motion, flicker;  // flicker: mean_abs only
};

// The poses animate plays for `config` (its first layer), scored by `objective_block`, and the
// fraction of pixels whose binary coverage changes from frame to frame (frame 0 from the last).
Expected by_hand(const Pattern& pattern, const fs::path& config, const fs::path& guide, const Json& objective_block,
                 long long frames) {
  const AnimateConfig c = read_animate_config(config);
  const ShapeSet shapes = load_shapes(pattern.shapes);
  const Image g = load_guide(guide, pattern.width, pattern.height, c.layers.front().guide_options);
  const auto objective = make_objective(read_objective(objective_block, "test", "/objective"), g, shapes);
  Motion motion(pattern, c.layers.front().animation, frames);
  Expected e;
  RasterScratch rs;
  std::vector<std::vector<std::uint8_t>> masks;
  for (long long f = 0; f < frames; ++f) {
    Pattern pose;
    motion.next(pose);
    e.z.push_back(objective->evaluate(pose));
    masks.push_back(render_mask(pose, shapes, rs));
  }
  for (long long f = 0; f < frames; ++f) {
    const auto& a = masks[static_cast<std::size_t>((f + frames - 1) % frames)];
    const auto& b = masks[static_cast<std::size_t>(f)];
    std::size_t n = 0;
    for (std::size_t i = 0; i < a.size(); ++i) n += a[i] != b[i];
    e.motion.push_back(static_cast<double>(n) / static_cast<double>(a.size()));
    if (const auto* m = dynamic_cast<const MeanAbsDifference*>(objective.get())) {
      std::int64_t cost = 0;  // what the changed pixels cost: |U - 2G| each
      for (std::size_t i = 0; i < a.size(); ++i)
        if (a[i] != b[i]) cost += std::abs(m->pixel_weights()[i]);
      e.flicker.push_back(static_cast<double>(cost) / m->z_divisor());
    }
  }
  return e;
}

class AnimFidelity : public ::testing::Test {
 protected:
  void SetUp() override {
    pattern = test::random_pattern(64, 48, 14, 5, 14, 11);
    save_pattern(dir / "p.json", pattern);
    std::string pgm = "P5 64 48 255\n";  // a grey ramp with a white disc: density blurs part of it
    for (int y = 0; y < 48; ++y)
      for (int x = 0; x < 64; ++x)
        pgm += static_cast<char>((x - 40) * (x - 40) + (y - 24) * (y - 24) < 120 ? 255 : 3 * x);
    test::write_text(dir / "guide.pgm", pgm);
  }
  fs::path config(const std::string& extra) {
    const fs::path p = dir / "c.json";
    test::write_text(p, R"({"seed": 3, "guide": {"path": "guide.pgm"}, "animation": {"fps": 24})" + extra + "}");
    return p;
  }
  void expect_frames(const fs::path& out, const Expected& e) {
    const auto z = read_dataset(out / "animation.h5", "/animation/z_frame");
    const auto m = read_dataset(out / "animation.h5", "/animation/motion_frame");
    ASSERT_EQ(z.size(), e.z.size());
    ASSERT_EQ(m.size(), e.motion.size());
    for (std::size_t f = 0; f < z.size(); ++f) {
      EXPECT_EQ(z[f], e.z[f]) << "frame " << f;  // the same poses, scored by the same code: the same bits
      EXPECT_EQ(m[f], e.motion[f]) << "frame " << f;
    }
    double sum = 0;
    for (double v : e.motion) sum += v;
    EXPECT_GT(sum, 0.0);  // the pattern moves
    H5::H5File h5((out / "animation.h5").string(), H5F_ACC_RDONLY);
    ASSERT_EQ(h5.nameExists("/animation/flicker_frame"), !e.flicker.empty());
    if (!e.flicker.empty()) {
      EXPECT_EQ(read_dataset(out / "animation.h5", "/animation/flicker_frame"), e.flicker);
    }
  }
  test::TempDir dir;
  Pattern pattern;
};

TEST_F(AnimFidelity, FramesAreScoredByTheConfigsObjectiveAndTheirMotionMeasured) {
  const auto c = config(R"(, "objective": {"type": "mean_abs"})");
  const auto r =
      test::run_cli({"animate", (dir / "p.json").string(), c.string(), "--frames", "8", "-o", (dir / "a").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  expect_frames(dir / "a", by_hand(pattern, c, dir / "guide.pgm", Json{{"type", "mean_abs"}}, 8));
}

TEST_F(AnimFidelity, APatternFileWithoutAnObjectiveIsScoredByTheDefault) {
  const auto c = config("");
  const auto r =
      test::run_cli({"animate", (dir / "p.json").string(), c.string(), "--frames", "6", "-o", (dir / "a").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Expected density = by_hand(pattern, c, dir / "guide.pgm", Json::object(), 6);
  expect_frames(dir / "a", density);
  EXPECT_NE(density.z,
            by_hand(pattern, c, dir / "guide.pgm", Json{{"type", "mean_abs"}}, 6).z);  // the test can tell them apart
}

TEST_F(AnimFidelity, ARunIsScoredByTheObjectiveItWasOptimizedUnder) {
  test::write_text(
      dir / "opt.json",
      R"({"seed": 3, "size": [64, 48], "objective": {"type": "density", "sigma": 1.5}, "track": {"preview": false},
                                        "stop": {"max_iterations": 30}})");
  const auto o = test::run_cli({"optimize", (dir / "opt.json").string(), "--guide", (dir / "guide.pgm").string(), "-o",
                                (dir / "run.h5").string(), "--quiet"});
  ASSERT_EQ(o.exit_code, 0) << o.err;
  const auto c = config("");  // no objective: the run's
  const auto r =
      test::run_cli({"animate", (dir / "run.h5").string(), c.string(), "--frames", "6", "-o", (dir / "a").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Pattern run = load_run_pattern(dir / "run.h5");
  expect_frames(dir / "a", by_hand(run, c, dir / "guide.pgm", Json{{"type", "density"}, {"sigma", 1.5}}, 6));
}

TEST_F(AnimFidelity, ABadObjectiveInTheConfigNamesTheField) {
  const auto c = config(R"(, "objective": {"type": "density", "sigma": 0})");
  const auto r =
      test::run_cli({"animate", (dir / "p.json").string(), c.string(), "--frames", "4", "-o", (dir / "a").string()});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("c.json: /objective/sigma = 0"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "a"));
}

// The flicker bound (framework/animate/flicker_bound.h) as animate writes it.
double read_attribute(const fs::path& file, const char* name) {
  H5::H5File h5(file.string(), H5F_ACC_RDONLY);
  double v = 0;
  h5.openGroup("/animation").openAttribute(name).read(H5::PredType::NATIVE_DOUBLE, &v);
  return v;
}

bool has_member(const fs::path& file, const char* name) {
  H5::H5File h5(file.string(), H5F_ACC_RDONLY);
  return h5.nameExists(name);
}

class FlickerInAnimate : public ::testing::Test {
 protected:
  void SetUp() override {
    save_pattern(dir / "p.json", test::random_pattern(64, 48, 14, 5, 14, 11));
    std::string pgm = "P5 64 48 255\n";  // a white disc on black with a grey ramp beside it
    for (int y = 0; y < 48; ++y)
      for (int x = 0; x < 64; ++x)
        pgm += static_cast<char>((x - 40) * (x - 40) + (y - 24) * (y - 24) < 120 ? 255 : x < 20 ? 12 * x : 0);
    test::write_text(dir / "guide.pgm", pgm);
  }
  test::CliResult animate(const std::string& objective, int frames) {
    test::write_text(dir / "c.json", R"({"seed": 3, "guide": {"path": "guide.pgm"}, "objective": )" + objective + "}");
    return test::run_cli({"animate", (dir / "p.json").string(), (dir / "c.json").string(), "--frames",
                          std::to_string(frames), "-o", (dir / "a").string(), "--force"});
  }
  test::TempDir dir;
};

// What animate writes is the bound of its own frames: at most their mean z, above z_LB when they move.
TEST_F(FlickerInAnimate, TheFileCarriesTheBoundOfItsFramesUnderMeanAbs) {
  const auto r = animate(R"({"type": "mean_abs"})", 24);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const fs::path f = dir / "a" / "animation.h5";
  const auto z = read_dataset(f, "/animation/z_frame");
  const auto flicker = read_dataset(f, "/animation/flicker_frame");
  ASSERT_EQ(flicker.size(), z.size());
  double mean = 0.0;
  for (double v : z) mean += v / static_cast<double>(z.size());
  const double bound = read_attribute(f, "z_flicker_bound");
  EXPECT_LE(bound, mean);
  double moved = 0.0;
  for (double v : flicker) moved += v;
  EXPECT_GT(moved, 0.0);
  EXPECT_NE(r.out.find("with this motion mean z >= "), std::string::npos) << r.out;
}

TEST_F(FlickerInAnimate, NoBoundUnderABlurringObjective) {
  const auto r = animate(R"({"type": "density", "sigma": 2})", 6);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(has_member(dir / "a" / "animation.h5", "/animation/flicker_frame"));
  EXPECT_EQ(r.out.find("with this motion"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace lp
