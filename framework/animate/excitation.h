#pragma once
// Stage 1 of the paper's animation (section 4.2): a random excitation whose amplitude spectrum
// follows 1/f^beta, built in the frequency domain and brought to the time domain with FFTW.
//
// Two deliberate readings of the paper:
//  - The paper says the spectrum's *power* goes as 1/f^beta, but its construction draws the
//    *amplitude* of bin i from Normal(1/(i f)^beta, m / (i f)^beta). We follow the construction,
//    so the amplitude spectrum goes as 1/f^beta and the power spectrum as 1/f^(2 beta).
//  - The paper says the samples lie in [0, 1]. A signal whose bin 0 is zero has mean zero, so it
//    cannot; we keep the mean at zero (the shapes sway around their optimized places, which is
//    why the paper zeroes bin 0) and scale so the largest |sample| is 1: samples lie in [-1, 1].
//  - The paper writes N(mu, sigma^2) "with ... variance sigma = m mu". sigma is used as the
//    standard deviation, as N(mu, sigma^2) has it: sigma = m mu, variance (m mu)^2.
#include <cstddef>
#include <vector>

#include "framework/core/rng.h"

namespace lp {

struct ExcitationSpec {
  int samples = 2000;      // N
  double fps = 30.0;       // k; the frequency step is k / N
  double beta = 1.0;       // spectral exponent
  double deviation = 0.1;  // m: sigma of each bin's amplitude as a fraction of its mean
};

// Holds an FFTW plan for one length; plans are created and destroyed under the project's one
// FFTW planner mutex (framework/post/fftw_planner.h: the planner is not thread-safe), and
// executing one is. FFTW_ESTIMATE planning never times
// anything, so the same length always gets the same algorithm and bit-identical samples.
class ExcitationGenerator {
 public:
  explicit ExcitationGenerator(int samples);
  ~ExcitationGenerator();
  ExcitationGenerator(const ExcitationGenerator&) = delete;
  ExcitationGenerator& operator=(const ExcitationGenerator&) = delete;

  int samples() const { return n_; }
  // N real samples with mean zero and max |sample| = 1 (all zero only if every amplitude drew
  // negative, which needs deviation >> 1, or for N = 1: a one-frame loop stands still). Draws
  // amplitudes, then phases, from `stream`. Periodic in N, as an inverse DFT is.
  std::vector<double> generate(const ExcitationSpec& spec, Stream& stream);

 private:
  int n_;
  void* spectrum_;  // fftw_complex[n/2 + 1]
  double* signal_;  // double[n]
  void* plan_;      // fftw_plan
};

// Convenience: one excitation with a temporary generator.
std::vector<double> make_excitation(const ExcitationSpec& spec, Stream& stream);

}  // namespace lp
