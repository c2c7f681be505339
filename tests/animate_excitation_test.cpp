// Stage 1 excitations: the amplitude spectrum follows 1/f^beta as the paper constructs it (so
// the power spectrum goes as 1/f^(2 beta)), the mean is zero, and the peak is scaled to 1.
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <mutex>
#include <vector>

#include <fftw3.h>

#include "framework/animate/excitation.h"
#include "framework/post/fftw_planner.h"

namespace lp {
namespace {

// |X_i| for i = 1 .. N/2 - 1 of a real signal (our own forward FFT, independent of the generator).
std::vector<double> amplitude_spectrum(const std::vector<double>& x) {
  const int n = static_cast<int>(x.size());
  std::vector<double> in(x);
  std::vector<std::complex<double>> out(n / 2 + 1);
  std::lock_guard lock(fftw_planner_mutex());  // the whole transform: it is tiny
  fftw_plan plan = fftw_plan_dft_r2c_1d(n, in.data(), reinterpret_cast<fftw_complex*>(out.data()), FFTW_ESTIMATE);
  fftw_execute(plan);
  fftw_destroy_plan(plan);
  std::vector<double> a;
  for (int i = 1; i < n / 2; ++i) a.push_back(std::abs(out[i]));
  return a;
}

// Least-squares slope of log |X_i| against log f_i.
double loglog_slope(const std::vector<double>& amp, double df) {
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int m = 0;
  for (std::size_t k = 0; k < amp.size(); ++k) {
    if (amp[k] <= 0.0) continue;
    const double lx = std::log((k + 1) * df), ly = std::log(amp[k]);
    sx += lx, sy += ly, sxx += lx * lx, sxy += lx * ly;
    ++m;
  }
  return (m * sxy - sx * sy) / (m * sxx - sx * sx);
}

class ExcitationSlope : public ::testing::TestWithParam<double> {};

TEST_P(ExcitationSlope, AmplitudeSlopeIsMinusBetaOverTwentySeeds) {
  const double beta = GetParam();
  ExcitationSpec spec;  // the paper's N = 2000, k = 30
  spec.beta = beta;
  ExcitationGenerator gen(spec.samples);
  double sum = 0.0;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    Stream s(seed, 0, 0, Purpose::Test);
    const auto x = gen.generate(spec, s);
    sum += loglog_slope(amplitude_spectrum(x), spec.fps / spec.samples);
  }
  EXPECT_NEAR(sum / 20.0, -beta, 0.15);
}

INSTANTIATE_TEST_SUITE_P(Betas, ExcitationSlope, ::testing::Values(1.0, 2.0));

TEST(Excitation, MeanZeroPeakOneFiniteAndReal) {
  for (int n : {2000, 1999, 64}) {
    ExcitationSpec spec;
    spec.samples = n;
    Stream s(3, 0, 0, Purpose::Test);
    const auto x = make_excitation(spec, s);
    ASSERT_EQ(static_cast<int>(x.size()), n);
    double mean = 0.0, peak = 0.0;
    for (double v : x) {
      ASSERT_TRUE(std::isfinite(v));
      mean += v;
      peak = std::max(peak, std::abs(v));
    }
    EXPECT_NEAR(mean / n, 0.0, 1e-12) << n;
    EXPECT_DOUBLE_EQ(peak, 1.0) << n;
    // A real signal's spectrum is conjugate-symmetric by construction; check the generator really
    // put nothing at DC, which is what keeps the shapes centred on their optimized places.
    std::vector<double> in(x);
    std::vector<std::complex<double>> out(n / 2 + 1);
    std::lock_guard lock(fftw_planner_mutex());
    fftw_plan plan = fftw_plan_dft_r2c_1d(n, in.data(), reinterpret_cast<fftw_complex*>(out.data()), FFTW_ESTIMATE);
    fftw_execute(plan);
    fftw_destroy_plan(plan);
    EXPECT_LT(std::abs(out[0]), 1e-9 * n);
  }
}

TEST(Excitation, SameStreamSameSamplesOtherStreamOtherSamples) {
  ExcitationSpec spec;
  Stream a(5, 1, 2, Purpose::Animate), b(5, 1, 2, Purpose::Animate), c(5, 1, 3, Purpose::Animate);
  const auto xa = make_excitation(spec, a), xb = make_excitation(spec, b), xc = make_excitation(spec, c);
  EXPECT_EQ(xa, xb);
  EXPECT_NE(xa, xc);
}

TEST(Excitation, LoopsSmoothlyBecauseTheInverseTransformIsPeriodic) {
  // Wrapping from sample N-1 to 0 must be no bigger a jump than typical neighbouring steps.
  ExcitationSpec spec;
  spec.beta = 2.0;
  Stream s(9, 0, 0, Purpose::Test);
  const auto x = make_excitation(spec, s);
  double largest = 0.0;
  for (std::size_t t = 1; t < x.size(); ++t) largest = std::max(largest, std::abs(x[t] - x[t - 1]));
  EXPECT_LE(std::abs(x.front() - x.back()), largest);
}

}  // namespace
}  // namespace lp
