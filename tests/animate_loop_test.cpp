// Seamless loops (issue 16, item 2): each oscillator starts in its periodic steady state, so the
// motion repeats after the sequence's length, clamped or not, pooled or not, and the last frame
// leads into the first as smoothly as any frame into the next.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "framework/animate/animator.h"
#include "framework/animate/motion.h"
#include "framework/animate/periodic.h"
#include "framework/core/rng.h"
#include "tests/support/random_pattern.h"

namespace lp {
namespace {

std::vector<double> random_force(int n, std::uint64_t seed) {
  Stream s(seed, 0, 0, Purpose::Animate, 7);
  std::vector<double> p(static_cast<std::size_t>(n));
  for (double& v : p) v = s.uniform(-50.0, 50.0);
  return p;
}

TEST(Periodic, StartComesBackAfterOnePeriodAndIsWhereRestSettles) {
  for (const auto& [hz, zeta, n] : {std::tuple{0.8, 0.2, 300}, std::tuple{0.25, 0.3, 37}, std::tuple{2.0, 0.05, 1000},
                                    std::tuple{1.0, 0.5, 1}, std::tuple{0.5, 0.02, 7}}) {
    const auto k = oscillator_coefficients(hz, zeta, 1.0 / 30.0);
    const auto p = random_force(n, static_cast<std::uint64_t>(n));
    const OscillatorState s0 = periodic_start(k, step_matrix_power(k, n), p);
    Oscillator o(k, p[0], s0.u, s0.v);
    for (int t = 1; t <= n; ++t) o.step(p[static_cast<std::size_t>(t % n)]);
    const double scale = 1.0 + std::abs(s0.u) + std::abs(s0.v);
    EXPECT_NEAR(o.displacement(), s0.u, 1e-9 * scale) << hz << " " << zeta << " " << n;
    EXPECT_NEAR(o.velocity(), s0.v, 1e-9 * scale) << hz << " " << zeta << " " << n;
    // Brute force: from rest, the transient dies away and what is left is the periodic solution.
    Oscillator rest(k, p[0]);
    const long long periods = static_cast<long long>(std::ceil(40.0 / (zeta * 2.0 * 3.14159 * hz * n / 30.0))) + 1;
    for (long long t = 1; t <= periods * n; ++t) rest.step(p[static_cast<std::size_t>(t % n)]);
    EXPECT_NEAR(rest.displacement(), s0.u, 1e-7 * scale);
    EXPECT_NEAR(rest.velocity(), s0.v, 1e-7 * scale);
  }
}

TEST(Periodic, MatrixPowerIsRepeatedMultiplication) {
  const auto k = oscillator_coefficients(0.8, 0.2, 1.0 / 24.0);
  Eigen::Matrix2d a, slow = Eigen::Matrix2d::Identity();
  a << k.a, k.b, k.ap, k.bp;
  for (int n = 0; n <= 70; ++n) {
    EXPECT_LT((step_matrix_power(k, n) - slow).cwiseAbs().maxCoeff(), 1e-12) << n;
    slow = slow * a;
  }
}

AnimationOptions wild(bool clamps) {
  AnimationOptions o;
  o.seed = 11;
  o.group.major = 40;
  o.group.minor = 15;
  o.instance.offset = 8;
  o.instance.rotation = {25, 25, 30};
  o.instance.oscillator.frequency = 1.5;
  if (clamps) {
    o.group.range = 10;
    o.instance.offset_range = 2;
    o.instance.rotation_range = {5, 7, 9};
  } else {
    o.group.range = o.instance.offset_range = 1e9;
    o.instance.rotation_range = {1e9, 1e9, 1e9};
  }
  return o;
}

double pose_distance(const Pattern& a, const Pattern& b) {
  double worst = 0.0;
  for (std::size_t i = 0; i < a.instances.size(); ++i) {
    worst =
        std::max({worst, std::abs(a.instances[i].x - b.instances[i].x), std::abs(a.instances[i].y - b.instances[i].y)});
    for (int k = 0; k < 3; ++k)
      worst = std::max(worst, std::abs(a.instances[i].rotation[k] - b.instances[i].rotation[k]));
  }
  return worst;
}

TEST(MotionLoop, StateAndPoseAfterOnePeriodAreTheStartWithAndWithoutClampsAndPooling) {
  struct Case {
    int instances;
    bool clamps;
    long long frames;
  };
  for (const Case c : {Case{60, false, 300}, Case{60, true, 300}, Case{1500, true, 120}, Case{1500, false, 97}}) {
    const Pattern base = test::random_pattern(640, 480, c.instances, 6, 16, 8);
    const AnimationOptions o = wild(c.clamps);
    Motion m(base, o, c.frames);
    ASSERT_EQ(m.period(), c.frames);
    const auto start = m.oscillator_states();
    Pattern first, pose;
    m.next(first);
    for (long long f = 1; f < c.frames; ++f) m.next(pose);
    const auto after = m.oscillator_states();  // after N steps
    ASSERT_EQ(after.size(), start.size());
    double worst = 0.0, size = 0.0;
    for (std::size_t i = 0; i < start.size(); ++i)
      for (int k = 0; k < 2; ++k)
        worst = std::max(worst, std::abs(after[i][k] - start[i][k])), size = std::max(size, std::abs(start[i][k]));
    EXPECT_LT(worst, 1e-9 * (1.0 + size)) << c.instances << " instances, clamps " << c.clamps;
    EXPECT_GT(size, 1.0);  // the oscillators are not all at rest: the test would be vacuous
    m.next(pose);          // frame N: frame 0 again
    EXPECT_LT(pose_distance(pose, first), 1e-9) << c.instances << " instances, clamps " << c.clamps;
    EXPECT_GT(pose_distance(first, base), 0.5);  // frame 0 is a moving pose, not the rest pose
  }
}

// Mean absolute difference between two frames.
double mad(const Image& a, const Image& b) {
  double s = 0.0;
  for (std::size_t i = 0; i < a.data.size(); ++i) s += std::abs(a.data[i] - b.data[i]);
  return s / static_cast<double>(a.data.size());
}

// The ratio of the last-to-first difference of a 300-frame sequence to the median consecutive one.
double seam_ratio(bool loop) {
  Pattern base = test::random_pattern(192, 128, 70, 10, 22, 12);
  for (std::size_t i = 0; i < base.instances.size(); ++i) base.instances[i].color = {0.9f, 0.5f + 0.004f * i, 0.2f};
  const ShapeSet shapes = test::builtin_shapes();
  AnimationOptions o;
  o.loop = loop;
  o.seed = 5;
  AnimationJob job;
  job.layers.emplace_back(&base, &shapes, o);
  job.frames = 300;
  Image first, previous;
  std::vector<double> steps;
  double seam = 0.0;
  job.on_frame = [&](long long index, const Image& im) {
    if (index == 0) first = im;
    else steps.push_back(mad(previous, im));
    if (index == job.frames - 1) seam = mad(im, first);
    previous = im;
  };
  run_animation(job);
  std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
  return seam / steps[steps.size() / 2];
}

TEST(MotionLoop, LastFrameLeadsIntoTheFirstAsSmoothlyAsConsecutiveFrames) {
  EXPECT_LE(seam_ratio(true), 1.5);
  EXPECT_GT(seam_ratio(false), 3.0);  // starting at rest leaves a jump: the measure can fail
}

TEST(MotionLoop, NeedsTheSequenceLength) {
  const Pattern base = test::random_pattern(64, 64, 5, 6, 10, 1);
  EXPECT_THROW(Motion(base, AnimationOptions{}, 0), std::invalid_argument);
  EXPECT_THROW(Motion(base, AnimationOptions{}, kMaxLoopFrames + 1), std::invalid_argument);
  Motion one(base, AnimationOptions{}, 1);  // a one-frame loop stands still
  Pattern a, b;
  one.next(a);
  one.next(b);
  EXPECT_EQ(pose_distance(a, b), 0.0);
}

}  // namespace
}  // namespace lp
