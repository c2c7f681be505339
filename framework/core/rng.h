#pragma once
// Deterministic random streams. Every random number in lightplan comes from a Stream keyed by
// (run seed, iteration, candidate, purpose), never from global or thread-local state, so a run is
// bit-identical whatever the thread count and whichever thread evaluates which candidate.
// The generator is SplitMix64 over a counter: cheap to construct per (key), statistically sound
// for this use, and independent of the standard library (std:: distributions differ between
// implementations, so the uniform and Box-Muller transforms are our own).
#include <cmath>
#include <cstdint>
#include <numbers>

namespace lp {

// Names what a stream is for, so two uses with the same (iteration, candidate) never share numbers.
enum class Purpose : std::uint64_t {
  InitialPattern = 1,
  Propose = 2,
  Create = 3,
  Animate = 4,
  Colour = 5,
  Groups = 6,
  Test = 7,
  Accept = 8,
  Strategy = 9,
};

constexpr std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

class Stream {
 public:
  Stream(std::uint64_t seed, std::uint64_t a, std::uint64_t b, Purpose purpose, std::uint64_t c = 0)
      : state_(mix64(mix64(mix64(mix64(seed ^ 0x6a09e667f3bcc909ULL) ^ a) ^ (b + 0x3c6ef372fe94f82bULL)) ^
                     (static_cast<std::uint64_t>(purpose) * 0x9e3779b97f4a7c15ULL + c))) {}

  std::uint64_t next_u64() {
    state_ += 0x9e3779b97f4a7c15ULL;
    return mix64(state_);
  }
  // Uniform in [0, 1) with 53 random bits.
  double uniform() { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // Uniform integer in [0, n); n > 0. Multiply-shift: the bias is below 2^-32 for n < 2^32.
  std::uint32_t below(std::uint32_t n) {
    return static_cast<std::uint32_t>(((next_u64() >> 32) * static_cast<std::uint64_t>(n)) >> 32);
  }
  // Standard normal by Box-Muller; the second value of each pair is kept for the next call.
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u1 = 1.0 - uniform();  // (0, 1]: log stays finite
    const double u2 = uniform();
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double t = 2.0 * std::numbers::pi * u2;
    spare_ = r * std::sin(t);
    has_spare_ = true;
    return r * std::cos(t);
  }
  double normal(double mean, double sigma) { return mean + sigma * normal(); }

 private:
  std::uint64_t state_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace lp
