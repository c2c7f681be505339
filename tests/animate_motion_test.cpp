// Stage 2 motion, the animation config blocks, and the frame pipeline's determinism.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include <tbb/global_control.h>

#include "framework/animate/animator.h"
#include "framework/animate/motion.h"
#include "framework/core/error.h"
#include "tests/support/random_pattern.h"

namespace lp {
namespace {

using ::testing::HasSubstr;

AnimationOptions lively() {
  // Magnitudes well above the ranges, so the clamps are exercised on most frames.
  AnimationOptions o;
  o.seed = 4;
  o.group.major = 80;
  o.group.minor = 40;
  o.group.range = 12;
  o.instance.offset = 20;
  o.instance.offset_range = 3;
  o.instance.rotation = {40, 40, 40};
  o.instance.rotation_range = {5, 7, 9};
  o.instance.oscillator.frequency = 2.0;
  return o;
}

TEST(AnimMotion, FrameZeroIsTheBasePatternAndLaterFramesMove) {
  const Pattern base = test::random_pattern(320, 240, 50, 8, 20, 1);
  AnimationOptions o;
  o.loop = false;  // the paper's start at rest
  Motion m(base, o);
  Pattern pose;
  m.next(pose);
  for (std::size_t i = 0; i < base.instances.size(); ++i) {
    EXPECT_EQ(pose.instances[i].x, base.instances[i].x);
    EXPECT_EQ(pose.instances[i].rotation, base.instances[i].rotation);
  }
  double moved = 0.0;
  for (int f = 1; f < 60; ++f) m.next(pose);
  for (std::size_t i = 0; i < base.instances.size(); ++i) moved += std::abs(pose.instances[i].x - base.instances[i].x);
  EXPECT_GT(moved / base.instances.size(), 0.1);
}

TEST(AnimMotion, EveryFramesOffsetsStayInsideTheConfiguredRanges) {
  const Pattern base = test::random_pattern(400, 300, 120, 8, 20, 2);
  AnimationOptions o = lively();
  o.loop = false;
  Motion m(base, o);
  Pattern pose;
  int clamped_frames = 0;
  for (int f = 0; f < 2500; ++f) {  // past N = 2000: the excitation loops
    m.next(pose);
    bool clamped = false;
    for (int g = 0; g < m.groups(); ++g) {
      const auto& d = m.group_offset(g);
      ASSERT_LE(std::hypot(d[0], d[1]), o.group.range + 1e-9) << "frame " << f;
      clamped |= std::hypot(d[0], d[1]) > o.group.range - 1e-6;
    }
    for (std::size_t i = 0; i < base.instances.size(); ++i) {
      const auto& off = m.instance_offset(i);
      ASSERT_LE(std::hypot(off.dx, off.dy), o.instance.offset_range + 1e-9);
      for (int k = 0; k < 3; ++k) {
        ASSERT_LE(std::abs(off.rotation[k]), o.instance.rotation_range[k]);
        ASSERT_LE(std::abs(pose.instances[i].rotation[k] - base.instances[i].rotation[k]),
                  o.instance.rotation_range[k] + 1e-9);
      }
      const double dx = pose.instances[i].x - base.instances[i].x, dy = pose.instances[i].y - base.instances[i].y;
      ASSERT_LE(std::hypot(dx, dy), o.group.range + o.instance.offset_range + 1e-9);
    }
    clamped_frames += clamped;
  }
  EXPECT_GT(clamped_frames, 100);  // the test would be vacuous otherwise
}

TEST(AnimMotion, GroupsComeFromTheInstanceCountAndPooledSignalsStayBounded) {
  const Pattern base = test::random_pattern(400, 300, 100, 8, 20, 3);
  AnimationOptions o = lively();
  o.signal_pool = 7;  // most instances share a time-shifted excitation
  Motion m(base, o, 200);
  EXPECT_EQ(m.groups(), o.group_count(100));
  EXPECT_EQ(o.group_count(100), 5);
  Pattern pose;
  for (int f = 0; f < 200; ++f) m.next(pose);
  for (std::size_t i = 0; i < base.instances.size(); ++i)
    EXPECT_LE(std::hypot(m.instance_offset(i).dx, m.instance_offset(i).dy), 3 + 1e-9);
}

TEST(AnimMotion, WindAngleTurnsTheMajorMotion) {
  // With no minor magnitude and no instance motion, every group moves along the wind.
  const Pattern base = test::random_pattern(400, 300, 40, 8, 20, 5);
  AnimationOptions o;
  o.group.minor = 0;
  o.group.range = 1000;
  o.instance.offset = 0;
  o.instance.rotation = {0, 0, 0};
  o.wind_angle = 90;  // +y
  Motion m(base, o, 100);
  Pattern pose;
  for (int f = 0; f < 100; ++f) m.next(pose);
  for (int g = 0; g < m.groups(); ++g)
    EXPECT_NEAR(m.group_offset(g)[0], 0.0, 1e-9 * (1 + std::abs(m.group_offset(g)[1])));
}

std::uint64_t hash_frame(const Image& im) {
  std::uint64_t h = 1469598103934665603ULL;
  for (float v : im.data) {
    std::uint32_t bits;
    std::memcpy(&bits, &v, 4);
    h = (h ^ bits) * 1099511628211ULL;
  }
  return h;
}

std::vector<std::uint64_t> frame_hashes(int threads) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  Pattern base = test::random_pattern(256, 160, 80, 10, 24, 6);
  const ShapeSet shapes = test::builtin_shapes();
  FrameOptions fo;
  fo.palette = {{1.0f, 0.8f, 0.5f}, {0.3f, 0.6f, 1.0f}};
  apply_colors(base, fo, 9);
  AnimationJob job;
  job.layers.emplace_back(&base, &shapes, lively());
  job.frames = 12;
  std::vector<std::uint64_t> hashes;
  job.on_frame = [&](long long index, const Image& im) {
    EXPECT_EQ(index, static_cast<long long>(hashes.size()));
    hashes.push_back(hash_frame(im));
  };
  const auto r = run_animation(job);
  EXPECT_EQ(r.frames, 12);
  EXPECT_FALSE(r.stopped);
  return hashes;
}

TEST(AnimPipeline, SameSeedGivesIdenticalFrameHashesAtOneAndTwoThreads) {
  const auto one = frame_hashes(1), two = frame_hashes(2);
  EXPECT_EQ(one, two);
  EXPECT_NE(one.front(), one.back());
}

TEST(AnimPipeline, StopFinishesTheFramesInFlightAndReportsIt) {
  const Pattern base = test::random_pattern(64, 48, 10, 4, 8, 7);
  const ShapeSet shapes = test::builtin_shapes();
  AnimationJob job;
  job.layers.emplace_back(&base, &shapes);
  job.frames = 100;
  long long delivered = 0;
  job.stop_requested = [&] { return delivered >= 5; };
  job.progress = [&](long long done) { delivered = done; };
  const auto r = run_animation(job);
  EXPECT_TRUE(r.stopped);
  EXPECT_GE(r.frames, 5);
  EXPECT_LT(r.frames, 100);
}

TEST(AnimOptions, ReadsEveryKeyAndRejectsBadValuesNamingTheField) {
  const Json good = Json::parse(R"({"fps": 24, "loop": false, "samples": 500, "groups": 3, "wind_angle": 30,
      "group": {"major": 10, "range": 20, "frequency": 0.3, "damping": 0.5},
      "instance": {"rotation": 4, "rotation_range": [1, 2, 3]}})");
  const AnimationOptions o = parse_animation_options(&good, "c.json", 5);
  EXPECT_EQ(o.fps, 24);
  EXPECT_EQ(o.samples, 500);
  EXPECT_EQ(o.groups, 3);
  EXPECT_EQ(o.seed, 5u);
  EXPECT_EQ(o.instance.rotation[1], 4);
  EXPECT_EQ(o.instance.rotation_range[2], 3);

  auto error = [](const char* text) {
    const Json j = Json::parse(text);
    try {
      parse_animation_options(&j, "c.json", 1);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_THAT(error(R"({"fps": 0})"), HasSubstr("c.json: /animation/fps"));
  EXPECT_THAT(error(R"({"group": {"damping": 1}})"), HasSubstr("/animation/group/damping"));
  EXPECT_THAT(error(R"({"instance": {"damping": 0}})"), HasSubstr("/animation/instance/damping"));
  EXPECT_THAT(error(R"({"instance": {"frequency": -1}})"), HasSubstr("/animation/instance/frequency"));
  EXPECT_THAT(error(R"({"instance": {"frequency": 20}})"), HasSubstr("below fps / 2"));
  EXPECT_THAT(error(R"({"group": {"range": -3}})"), HasSubstr("/animation/group/range"));
  EXPECT_THAT(error(R"({"instance": {"rotation_range": [1, -2, 3]}})"),
              HasSubstr("/animation/instance/rotation_range"));
  EXPECT_THAT(error(R"({"groups": 0})"), HasSubstr("/animation/groups"));
  EXPECT_THAT(error(R"({"wobble": 1})"), HasSubstr("wobble"));
  EXPECT_TRUE(parse_animation_options(nullptr, "c.json", 1).loop);
  EXPECT_THAT(error(R"({"loop": "yes"})"), HasSubstr("c.json: /animation/loop = \"yes\": must be true or false"));
  EXPECT_THAT(error(R"({"loop": 1})"), HasSubstr("/animation/loop = 1: must be true or false"));
  EXPECT_THAT(error(R"({"samples": 500})"),
              HasSubstr("/animation/samples = 500: is the excitation length of a motion that does not loop"));
}

TEST(AnimOptions, FramesBlockColoursAndMask) {
  const Json j = Json::parse(R"({"palette": ["#ff0000", [0, 1, 0]], "format": "tiff", "start_number": 0})");
  const FrameOptions o = parse_frame_options(&j, "c.json");
  ASSERT_EQ(o.palette.size(), 2u);
  EXPECT_EQ(o.palette[0][0], 1.0f);
  EXPECT_EQ(o.extension(), ".tif");
  Pattern p = test::random_pattern(64, 64, 30, 4, 8, 1);
  apply_colors(p, o, 3);
  Pattern q = p;
  apply_colors(q, o, 3);
  int red = 0;
  for (std::size_t i = 0; i < p.instances.size(); ++i) {
    EXPECT_EQ(p.instances[i].color, q.instances[i].color);
    EXPECT_TRUE(p.instances[i].color == o.palette[0] || p.instances[i].color == o.palette[1]);
    red += p.instances[i].color == o.palette[0];
  }
  EXPECT_GT(red, 0);
  EXPECT_LT(red, 30);

  const Json m = Json::parse(R"({"mask": true})");
  const FrameOptions mo = parse_frame_options(&m, "c.json");
  EXPECT_EQ(mo.style.background, (Color{1, 1, 1}));
  EXPECT_EQ(mo.style.foreground, (Color{0, 0, 0}));
  EXPECT_FALSE(mo.style.use_instance_colors);

  for (const char* bad : {R"({"palette": ["#12345"]})", R"({"palette": [[1, 2, 0]]})", R"({"palette": ["red"]})",
                          R"({"color_range": ["#000000"]})", R"({"mask": true, "palette": ["#ffffff"]})"}) {
    const Json b = Json::parse(bad);
    EXPECT_THROW(parse_frame_options(&b, "c.json"), InputError) << bad;
  }
}

}  // namespace
}  // namespace lp
