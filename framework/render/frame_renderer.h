#pragma once
// Antialiased, coloured frames. Each instance's coverage is computed on S sub-scanlines per pixel
// row with exact horizontal coverage (the box filter over each pixel's width), so edges get
// S * (sub-pixel x) levels; instances are then composited in pattern order with "over" (or added,
// for light that sums: not clamped, so overlapping light can pass 1). Colours are used as given:
// frames are rendered from linear-light colours (linear_light.h), previews from display values.
// Work is split into bands of rows across TBB threads; every
// pixel sees the same operations in the same order whatever the thread count, so frames are
// bit-identical for any number of threads.
#include <array>
#include <vector>

#include <Eigen/Core>

#include "framework/image/image.h"
#include "framework/pattern/pattern.h"
#include "framework/shape/shape.h"

namespace lp {

enum class Blend { Over, Add };

struct FrameStyle {
  std::array<float, 3> background{0.0f, 0.0f, 0.0f};
  bool use_instance_colors = true;  // else every instance gets `foreground`
  std::array<float, 3> foreground{1.0f, 1.0f, 1.0f};
  float opacity = 1.0f;
  Blend blend = Blend::Over;
  int subsamples = 4;  // sub-scanlines per pixel row
};

// Reusable buffers for one frame size; keep one per animation rather than per frame.
class FrameRenderer {
 public:
  // Renders into `out` (resized to the pattern's size, 3 channels).
  void render(const Pattern& pattern, const ShapeSet& shapes, const FrameStyle& style, Image& out);
  // Antialiased coverage only (1 channel, union of instances, in [0, 1]). With an opacity below 1
  // it is the alpha that "over" compositing of the instances gives, so a layer of one colour c
  // is exactly (c * alpha, alpha) premultiplied.
  void coverage(const Pattern& pattern, const ShapeSet& shapes, int subsamples, Image& out, float opacity = 1.0f);
  // The instances composited onto transparent black: 4 channels, colour premultiplied by alpha,
  // so the frame of a later layer is frame * (1 - alpha) + colour ("over") or frame + colour
  // ("add"). Bit-identical to render() on a black background in RGB.
  void render_premultiplied(const Pattern& pattern, const ShapeSet& shapes, const FrameStyle& style, Image& out);

 private:
  struct Projected {
    int first_point;
    int x0, y0, x1, y1;  // pixel bounds (rows in pixels)
  };
  void project_all(const Pattern& pattern, const ShapeSet& shapes, int subsamples);
  template <class Composite>
  void run_bands(const Pattern& pattern, const ShapeSet& shapes, int subsamples, int height, Composite&& composite);

  std::vector<Eigen::Vector2d> points_;
  std::vector<Projected> projected_;
};

}  // namespace lp
