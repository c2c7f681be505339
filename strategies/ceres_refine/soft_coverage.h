#pragma once
// The smooth surrogate of z that ceres_refine minimises. The pattern is seen at a reduced
// resolution (blocks of f x f pixels) where each instance's coverage is a differentiable function
// of its scale s and centre (x, y): its antialiased coverage at the starting placement (x0, y0, s0),
// box-filtered over a block and blurred, is precomputed once as a mask M, and
//   c_i(q) = M_i(c0 + (q - c) s0 / s)      (scaling about the centre, bilinear in M).
// Instances combine as independent coverages, c = 1 - prod(1 - c_i), and each reduced pixel with
// block-mean guide G contributes e = G (1 - c) + c (1 - G): the expected |b - G| of a binary pixel
// b that is lit with probability c, which equals z's per-pixel term whenever c is 0 or 1. The
// least-squares residual is r = sqrt(e + epsilon), so sum r^2 is the surrogate (plus a constant).
#include <vector>

#include "framework/image/image.h"
#include "framework/pattern/pattern.h"
#include "framework/shape/shape.h"

namespace lp {

struct SoftSettings {
  int downsample = 2;             // f
  double blur = 1.0;              // Gaussian sigma added to the box filter, full-resolution pixels
  double max_scale_change = 0.5;  // s stays within s0 (1 +/- this): bounds the footprints
  double max_offset = 0.0;        // |x - x0|, |y - y0| stay within this (0: centres fixed)
  double epsilon = 1e-3;
  int tile = 8;  // residual blocks are tile x tile reduced pixels
};

struct InstanceMask {
  double x0 = 0, y0 = 0, s0 = 1;
  double origin_x = 0, origin_y = 0;  // frame position of sample (0, 0); samples 1 pixel apart
  int w = 0, h = 0;
  std::vector<float> v;
  double reach = 0;  // largest distance from (x0, y0) of a non-zero sample
  // Bilinear value at frame point (px, py) and its gradient; 0 outside.
  double sample(double px, double py, double& gx, double& gy) const;
};

struct SoftModel {
  struct Tile {
    int x0, y0, x1, y1;          // reduced pixels, half-open
    std::vector<int> instances;  // whose footprints meet the tile
  };
  SoftSettings settings;
  int width = 0, height = 0;  // reduced size
  std::vector<float> guide;   // reduced, block means
  std::vector<InstanceMask> masks;
  std::vector<Tile> tiles;  // only tiles some instance meets
};

SoftModel build_soft_model(const Pattern& pattern, const ShapeSet& shapes, const Image& guide,
                           const SoftSettings& settings);

// Residuals of `tile` (row-major over its pixels) for the placement (s[j], x[j], y[j]) of each of
// its instances j. With `jacobian` (pixels x 3 per instance, row-major: d/ds, d/dx, d/dy of
// instance 0, then 1, ...) the derivatives too.
void tile_residuals(const SoftModel& model, const SoftModel::Tile& tile, const double* s, const double* x,
                    const double* y, double* residuals, double* jacobian);

// Sum of r^2 over every tile at the given placement of all instances (tests, reports).
double soft_cost(const SoftModel& model, const std::vector<Instance>& placement);

}  // namespace lp
