#include "framework/image/colour.h"

#include <algorithm>
#include <cmath>

namespace lp {

namespace {

double eotf(double v) { return v <= 0.04045 ? v / 12.92 : std::pow((v + 0.055) / 1.055, 2.4); }
double oetf(double v) { return v <= 0.0031308 ? v * 12.92 : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055; }

// Code k + 1 begins where 255 * oetf(v) reaches k + 0.5, at linear value threshold[k]. A
// bucket table of the code at each 1/kBuckets step starts the search; the steepest part of the
// curve (12.92 * 255 codes per unit near 0) crosses under one code per bucket, so at most one
// or two thresholds are stepped over.
constexpr int kBuckets = 4096;

struct Srgb8Table {
  float threshold[256];
  std::uint8_t bucket[kBuckets + 1];
  Srgb8Table() {
    for (int k = 0; k < 255; ++k) threshold[k] = static_cast<float>(eotf((k + 0.5) / 255.0));
    threshold[255] = 2.0f;  // never reached: inputs are clamped to 1
    for (int b = 0; b <= kBuckets; ++b) {
      const float v = static_cast<float>(b) / kBuckets;
      int code = 0;
      while (code < 255 && v >= threshold[code]) ++code;
      bucket[b] = static_cast<std::uint8_t>(code);
    }
  }
};

const Srgb8Table& srgb8_table() {
  static const Srgb8Table t;
  return t;
}

}  // namespace

float srgb_to_linear(float c) { return static_cast<float>(eotf(std::clamp(static_cast<double>(c), 0.0, 1.0))); }

std::array<float, 3> srgb_to_linear(const std::array<float, 3>& c) {
  return {srgb_to_linear(c[0]), srgb_to_linear(c[1]), srgb_to_linear(c[2])};
}

float linear_to_srgb(float v) {
  if (std::isnan(v)) return 0.0f;
  return static_cast<float>(oetf(std::clamp(static_cast<double>(v), 0.0, 1.0)));
}

std::uint8_t linear_to_srgb8(float v) {
  if (!(v > 0.0f)) return 0;  // NaN too
  if (v >= 1.0f) return 255;
  const Srgb8Table& t = srgb8_table();
  int code = t.bucket[static_cast<int>(v * kBuckets)];
  while (v >= t.threshold[code]) ++code;
  return static_cast<std::uint8_t>(code);
}

}  // namespace lp
