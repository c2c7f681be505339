#include "framework/animate/excitation.h"

#include <cmath>
#include <mutex>
#include <numbers>
#include <stdexcept>

#include <fftw3.h>

#include "framework/post/fftw_planner.h"

namespace lp {

ExcitationGenerator::ExcitationGenerator(int samples) : n_(samples) {
  if (samples < 1) throw std::invalid_argument("excitation needs at least 1 sample");
  spectrum_ = fftw_malloc(sizeof(fftw_complex) * static_cast<std::size_t>(n_ / 2 + 1));
  signal_ = static_cast<double*>(fftw_malloc(sizeof(double) * static_cast<std::size_t>(n_)));
  if (!spectrum_ || !signal_) throw std::bad_alloc();
  std::lock_guard lock(fftw_planner_mutex());
  plan_ = fftw_plan_dft_c2r_1d(n_, static_cast<fftw_complex*>(spectrum_), signal_, FFTW_ESTIMATE);
  if (!plan_) throw std::runtime_error("FFTW could not plan an inverse transform");
}

ExcitationGenerator::~ExcitationGenerator() {
  {
    std::lock_guard lock(fftw_planner_mutex());
    fftw_destroy_plan(static_cast<fftw_plan>(plan_));
  }
  fftw_free(spectrum_);
  fftw_free(signal_);
}

std::vector<double> ExcitationGenerator::generate(const ExcitationSpec& spec, Stream& stream) {
  auto* bins = static_cast<fftw_complex*>(spectrum_);
  const int half = n_ / 2;  // bins 1..half carry the signal; bin half is Nyquist when n is even
  const double df = spec.fps / n_;
  std::vector<double> amplitude(static_cast<std::size_t>(half) + 1, 0.0);
  for (int i = 1; i <= half; ++i) {
    const double mu = 1.0 / std::pow(i * df, spec.beta);
    amplitude[i] = std::max(0.0, stream.normal(mu, spec.deviation * mu));
  }
  bins[0][0] = bins[0][1] = 0.0;  // no static offset: the shapes sway around their places
  for (int i = 1; i <= half; ++i) {
    const double phase = stream.uniform(-std::numbers::pi, std::numbers::pi);
    bins[i][0] = amplitude[i] * std::cos(phase);
    bins[i][1] = amplitude[i] * std::sin(phase);
  }
  // The Nyquist bin of an even length is its own conjugate, so it must be real: keep the real
  // part of the drawn value. c2r supplies the conjugate half itself.
  if (n_ % 2 == 0) bins[half][1] = 0.0;
  fftw_execute(static_cast<fftw_plan>(plan_));

  double peak = 0.0;
  for (int t = 0; t < n_; ++t) peak = std::max(peak, std::abs(signal_[t]));
  std::vector<double> out(signal_, signal_ + n_);
  if (peak > 0.0)
    for (double& v : out) v /= peak;
  return out;
}

std::vector<double> make_excitation(const ExcitationSpec& spec, Stream& stream) {
  ExcitationGenerator g(spec.samples);
  return g.generate(spec, stream);
}

}  // namespace lp
