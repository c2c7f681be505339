#pragma once
// The periodic steady state of an oscillator (oscillator.h) under a force periodic in n steps,
// which is what makes a looping animation seamless (docs/animation.md, "Seamless loops").
//
// One step is linear in the state s = (u, v) and the force pair f[t] = (p[t], p[t+1]):
//   s[t+1] = A s[t] + B f[t],   A = [[a, b], [a', b']],   B = [[c, d], [c', d']].
// After n steps from s[0],  s[n] = A^n s[0] + sum_k A^(n-1-k) B f[k],  so the start that comes
// back to itself solves
//   (I - A^n) s[0] = sum_{k=0}^{n-1} A^(n-1-k) B f[k].
// The sum is the state after n steps from rest (so it costs one pass over the period), and
// I - A^n is invertible for any damping ratio above 0: A's eigenvalues have modulus
// exp(-zeta w dt) < 1.
#include <vector>

#include <Eigen/Core>

#include "framework/animate/oscillator.h"

namespace lp {

struct OscillatorState {
  double u = 0.0, v = 0.0;
};

// A^n by repeated squaring.
Eigen::Matrix2d step_matrix_power(const OscillatorCoefficients& k, long long n);

// The start of the solution periodic in p.size() steps for the force p[0..n-1] (p[n] = p[0]);
// `a_pow_n` is step_matrix_power(k, n).
OscillatorState periodic_start(const OscillatorCoefficients& k, const Eigen::Matrix2d& a_pow_n,
                               const std::vector<double>& p);

}  // namespace lp
