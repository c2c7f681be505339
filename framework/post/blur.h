#pragma once
// Soft shadows under sunshine (paper section 5.1): each frame is convolved with the image of the
// sun that a slit in the foliage projects onto the receiving plane, which both softens the shadows
// and turns every small gap into a round spot (the pin-hole effect).
//
// The "blur" config block, one of
//   {"distance_px": 400, "theta_deg": 0.5}                  disk, d in pixels
//   {"distance": 12.0, "pixel_size": 0.03, "theta_deg": 0.5}  disk, d and the pixel in scene units
//   {"filter_image": "sun.png", "radius_px": 6}              the artist's own filter image
// plus, for either kind,
//   "border": "clamp" (default) | "constant", "border_value": v (only with "constant", default 0)
//
// Design (disk radius against the paper's wording, the filter image's resampling and centre,
// borders, determinism across thread counts, channel pairing, cost and precision): docs/blur.md.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "framework/core/json_reader.h"
#include "framework/core/option_spec.h"
#include "framework/image/image.h"

namespace lp {

enum class BlurBorder { Clamp, Constant };

struct BorderRule {
  BlurBorder mode = BlurBorder::Clamp;
  float value = 0.0f;  // the padding value for Constant
};

struct BlurOptions {
  enum class Kernel { Disk, FilterImage };
  Kernel kernel = Kernel::Disk;
  double disk_radius_px = 0.0;         // d·tan θ, in pixels
  std::filesystem::path filter_image;  // resolved against the config's folder
  int filter_radius_px = -1;           // -1: the filter image at its stored size
  BorderRule border;
  // Where the block came from, for the errors that can only be raised once the frame size is known.
  std::string source;
  std::string pointer;
};

// Reads the "blur" block at `pointer` of `source`; relative paths are resolved against base_dir.
// Every problem is an InputError naming the field.
BlurOptions parse_blur_options(const Json& block, const std::string& source, const std::string& pointer,
                               const std::filesystem::path& base_dir);
// The listing of the "blur" block's keys.
std::vector<SectionSpec> blur_sections();

// An antialiased disk of this radius, unit sum; 1x1 (the identity) for radius < 0.5.
Image disk_kernel(double radius_px);

// Loads a filter image and turns it into a unit-sum kernel (radius_px < 0: stored size).
Image load_filter_kernel(const std::filesystem::path& path, int radius_px);

// The kernel the options describe, checked against the frame size (InputError if larger).
Image make_blur_kernel(const BlurOptions& options, int frame_width, int frame_height);

// Scales a kernel to unit sum in double precision; false if it sums to zero (or less).
bool normalize_kernel(Image& kernel);

// An FFT size >= min_size with prime factors 2, 3, 5, 7 only (FFTW is fast there), preferring
// 2^a 3^b when it is at most 10% larger.
int fft_friendly_size(int min_size, bool even = false);

// Frequency-domain convolution for one frame size. Construct once per animation (plans and the
// kernel's spectrum are made here), then apply() to every frame. Not safe to apply() from two
// threads at once (the buffers are shared); apply() itself runs in parallel with TBB.
class SoftShadowBlur {
 public:
  // `kernel`: 1 channel, any size up to the frame's, centre (w/2, h/2); used as given (normalise it
  // first if it should keep brightness). Throws std::invalid_argument on bad sizes.
  SoftShadowBlur(int width, int height, int channels, const Image& kernel, BorderRule border = {});
  // Builds the kernel from the options (InputError for bad filter images or oversized kernels).
  SoftShadowBlur(const BlurOptions& options, int width, int height, int channels);
  ~SoftShadowBlur();
  SoftShadowBlur(SoftShadowBlur&&) noexcept;
  SoftShadowBlur& operator=(SoftShadowBlur&&) noexcept;

  // Blurs in place. `frame` must have the size and channel count given at construction.
  void apply(Image& frame);

  bool is_identity() const;
  int padded_width() const;
  int padded_height() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace lp
