#pragma once
// Stage 2's building block: Duhamel's integral for a damped single-degree-of-freedom oscillator
//   u'' + 2 zeta w u' + w^2 u = p(t)      (unit mass, w = 2 pi f)
// advanced one time step per frame by the exact recurrence for an excitation that is linear
// between samples (Nigam & Jennings 1968; Chopra, Dynamics of Structures, section 5.2):
//   u[i+1] = A u[i] + B v[i] + C p[i] + D p[i+1]
//   v[i+1] = A' u[i] + B' v[i] + C' p[i] + D' p[i+1]
// Exact for piecewise-linear p and unconditionally stable, so one step per frame is enough
// (the paper's choice) whatever the frame rate.
namespace lp {

struct OscillatorCoefficients {
  double a, b, c, d;      // displacement row
  double ap, bp, cp, dp;  // velocity row
};

// `frequency_hz` > 0, `damping` (zeta) in (0, 1) (underdamped), `dt` > 0 seconds.
OscillatorCoefficients oscillator_coefficients(double frequency_hz, double damping, double dt);

class Oscillator {
 public:
  Oscillator() = default;
  Oscillator(const OscillatorCoefficients& k, double p0) : k_(k), p_(p0) {}
  Oscillator(const OscillatorCoefficients& k, double p0, double u0, double v0) : k_(k), u_(u0), v_(v0), p_(p0) {}

  // Moves from the current sample to the next, where the force is `p_next`; returns u.
  double step(double p_next) {
    const double u = k_.a * u_ + k_.b * v_ + k_.c * p_ + k_.d * p_next;
    const double v = k_.ap * u_ + k_.bp * v_ + k_.cp * p_ + k_.dp * p_next;
    u_ = u;
    v_ = v;
    p_ = p_next;
    return u_;
  }
  double displacement() const { return u_; }
  double velocity() const { return v_; }

 private:
  OscillatorCoefficients k_{};          // by value: a few hundred kB for thousands of oscillators, no dangling
  double u_ = 0.0, v_ = 0.0, p_ = 0.0;  // at rest unless a start is given
};

}  // namespace lp
