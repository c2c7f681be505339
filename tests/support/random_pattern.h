#pragma once
// Random patterns of the built-in shapes, for tests and benchmarks.
#include <cstdint>

#include "framework/image/image.h"
#include "framework/pattern/pattern.h"
#include "framework/shape/shape.h"

namespace lp::test {

// `count` instances of the triangle, square and circle on a width x height image, scales in
// [scale_lo, scale_hi], random rotations about all three axes unless `flat`.
Pattern random_pattern(int width, int height, int count, double scale_lo, double scale_hi, std::uint64_t seed,
                       bool flat = false);
ShapeSet builtin_shapes();
// A one-channel guide of independent uniform values in [0, 1): every pixel's grey differs, so a
// test of z sees every pixel the pattern touches.
Image random_guide(int width, int height,
                   std::uint64_t seed);  // triangle, square, circle, leaf: the shapes random_pattern indexes
// random_guide() left of column `split`, right of it black and white blocks of 6 pixels: density
// scores the left blurred and the right crisp.
Image half_grey_half_binary(int width, int height, int split, std::uint64_t seed);

}  // namespace lp::test
