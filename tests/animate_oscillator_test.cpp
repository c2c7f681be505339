// Duhamel's exact piecewise-linear recurrence against closed-form SDOF responses.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "framework/animate/oscillator.h"

namespace lp {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Oscillator, MatchesClosedFormStepResponse) {
  // A step is piecewise linear, so the recurrence is exact at any time step (here one frame).
  for (double zeta : {0.05, 0.3, 0.9}) {
    const double f = 1.3, dt = 1.0 / 30.0, p0 = 2.5;
    const double w = 2 * kPi * f, k = w * w, wd = w * std::sqrt(1 - zeta * zeta);
    const auto c = oscillator_coefficients(f, zeta, dt);
    Oscillator osc(c, p0);
    for (int i = 1; i <= 300; ++i) {
      const double u = osc.step(p0);
      const double t = i * dt;
      const double exact =
          p0 / k *
          (1 - std::exp(-zeta * w * t) * (std::cos(wd * t) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * t)));
      ASSERT_NEAR(u, exact, 1e-6 * p0 / k) << "zeta " << zeta << " step " << i;
    }
  }
}

TEST(Oscillator, MatchesClosedFormSinusoidResponse) {
  // p = p0 sin(W t) from rest. Linear interpolation of a sinusoid errs by about (W dt)^2 / 8, so
  // a fine step isolates the recurrence itself; the tolerance is relative to the static response.
  const double f = 0.8, zeta = 0.2, dt = 1e-4, p0 = 1.0, big_w = 2 * kPi * 0.5;
  const double w = 2 * kPi * f, k = w * w, wd = w * std::sqrt(1 - zeta * zeta);
  const double r = big_w / w, den = (1 - r * r) * (1 - r * r) + (2 * zeta * r) * (2 * zeta * r);
  const double us = p0 / k;
  auto steady = [&](double t) {
    return us * ((1 - r * r) * std::sin(big_w * t) - 2 * zeta * r * std::cos(big_w * t)) / den;
  };
  const double a = us * 2 * zeta * r / den;                 // cancels steady(0)
  const double steady_v0 = us * (1 - r * r) * big_w / den;  // steady'(0)
  const double b = (zeta * w * a - steady_v0) / wd;         // makes u'(0) = 0
  const auto c = oscillator_coefficients(f, zeta, dt);
  Oscillator osc(c, 0.0);
  double worst = 0.0;
  for (int i = 1; i <= 100000; ++i) {  // 10 s: transient and steady state
    const double t = i * dt;
    const double u = osc.step(p0 * std::sin(big_w * t));
    const double exact = steady(t) + std::exp(-zeta * w * t) * (a * std::cos(wd * t) + b * std::sin(wd * t));
    worst = std::max(worst, std::abs(u - exact));
  }
  EXPECT_LT(worst, 1e-6 * us);
}

TEST(Oscillator, StaysBoundedAtOneStepPerFrameEvenForFastOscillators) {
  // The recurrence is unconditionally stable: a 14 Hz oscillator stepped at 30 fps.
  const auto c = oscillator_coefficients(14.0, 0.05, 1.0 / 30.0);
  Oscillator osc(c, 1.0);
  for (int i = 0; i < 10000; ++i) ASSERT_LT(std::abs(osc.step(i % 2 ? 1.0 : -1.0)), 1.0);
}

TEST(Oscillator, RejectsOverdampedOrNonPositiveParameters) {
  EXPECT_THROW(oscillator_coefficients(0.0, 0.2, 0.1), std::invalid_argument);
  EXPECT_THROW(oscillator_coefficients(1.0, 1.0, 0.1), std::invalid_argument);
  EXPECT_THROW(oscillator_coefficients(1.0, 0.0, 0.1), std::invalid_argument);
  EXPECT_THROW(oscillator_coefficients(1.0, 0.5, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace lp
