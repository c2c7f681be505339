#pragma once
// What Motion and IdentityMotion share so that an id draws the same signals in both: the streams'
// kinds, the excitation tables' size cap, and the clamps.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>

namespace lp::motion_detail {

enum : std::uint64_t { kGroupKind = 0, kInstanceKind = 1, kInstanceShift = 2, kGroupShift = 3 };

// Excitation tables of one kind stay under this: a long loop (its excitations are as long as
// the sequence) shares fewer signals instead of growing without bound.
inline constexpr std::size_t kSignalBytes = std::size_t{256} << 20;

// The pool's size for owners of `axes` signals over `period` frames, given its limit.
inline std::size_t affordable_pool(int axes, long long period) {
  return std::max<std::size_t>(
      1, kSignalBytes / (sizeof(float) * static_cast<std::size_t>(axes) * static_cast<std::size_t>(period)));
}

inline double omega2(double hz) {
  const double w = 2.0 * std::numbers::pi * hz;
  return w * w;
}

inline void clamp_length(double& x, double& y, double limit) {
  const double len = std::hypot(x, y);
  if (len > limit) {
    const double s = len > 0.0 ? limit / len : 0.0;
    x *= s;
    y *= s;
  }
}

}  // namespace lp::motion_detail
