#include "framework/animate/oscillator.h"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace lp {

OscillatorCoefficients oscillator_coefficients(double frequency_hz, double zeta, double dt) {
  if (!(frequency_hz > 0.0) || !(zeta > 0.0 && zeta < 1.0) || !(dt > 0.0))
    throw std::invalid_argument("oscillator needs frequency > 0, damping in (0, 1), dt > 0");
  const double w = 2.0 * std::numbers::pi * frequency_hz;
  const double k = w * w;  // unit mass
  const double root = std::sqrt(1.0 - zeta * zeta);
  const double wd = w * root;
  const double e = std::exp(-zeta * w * dt);
  const double s = std::sin(wd * dt);
  const double co = std::cos(wd * dt);
  const double zr = zeta / root;
  const double two_z_wdt = 2.0 * zeta / (w * dt);

  OscillatorCoefficients c{};
  c.a = e * (zr * s + co);
  c.b = e * (s / wd);
  c.c = (two_z_wdt + e * (((1.0 - 2.0 * zeta * zeta) / (wd * dt) - zr) * s - (1.0 + two_z_wdt) * co)) / k;
  c.d = (1.0 - two_z_wdt + e * ((2.0 * zeta * zeta - 1.0) / (wd * dt) * s + two_z_wdt * co)) / k;
  c.ap = -e * (w / root) * s;
  c.bp = e * (co - zr * s);
  c.cp = (-1.0 / dt + e * ((w / root + zeta / (dt * root)) * s + co / dt)) / k;
  c.dp = (1.0 - e * (zr * s + co)) / (k * dt);
  return c;
}

}  // namespace lp
