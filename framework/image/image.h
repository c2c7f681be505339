#pragma once
// A float raster: row-major, channels interleaved. Guides are 1-channel images with values in
// [0, 1]; frames are 3- or 4-channel. Kept deliberately plain so pixel loops run over contiguous rows.
#include <cstddef>
#include <vector>

namespace lp {

struct Image {
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<float> data;

  Image() = default;
  Image(int w, int h, int c, float fill = 0.0f)
      : width(w), height(h), channels(c), data(static_cast<std::size_t>(w) * h * c, fill) {}

  std::size_t pixel_count() const { return static_cast<std::size_t>(width) * height; }
  float* row(int y) { return data.data() + static_cast<std::size_t>(y) * width * channels; }
  const float* row(int y) const { return data.data() + static_cast<std::size_t>(y) * width * channels; }
  float& at(int x, int y, int c = 0) { return row(y)[static_cast<std::size_t>(x) * channels + c]; }
  float at(int x, int y, int c = 0) const { return row(y)[static_cast<std::size_t>(x) * channels + c]; }
};

}  // namespace lp
