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
// Disk radius. The paper says "a circular kernel of radius d tan θ" and, two sentences later,
// "a circular white spot of diameter d tan θ", with θ = 0.5° the sun's angular *diameter*.
// Geometrically the spot's diameter is 2 d tan(θ/2) ≈ d tan θ, so "diameter" is the physically
// right reading; issue #6 asks for radius d·tan θ, and we follow the issue: the disk is twice as
// wide as the sun's true image. Artists who want the physical size give theta_deg = 0.25.
// theta_deg defaults to 0.5 and must satisfy 0 < theta_deg < 90; a disk radius below 0.5 px is
// the identity (apply() is then a no-op: a disk narrower than a pixel covers one pixel).
// The disk is antialiased: each kernel pixel holds the fraction of its area inside the disk
// (8x8 supersampled), and the kernel is normalised to unit sum.
//
// Filter image. Read as luminance with load_guide_native. With radius_px, it is resampled
// (separable triangle filter, area-averaging when shrinking) so that its longer side is
// 2·radius_px + 1 pixels and the other side keeps the aspect ratio; without radius_px it is used
// at its stored size. It is normalised to unit sum. Its centre is pixel (w/2, h/2) (integer
// division), so an even-sized image is offset by half a pixel. The kernel is applied as a
// convolution: a single bright pixel in the frame becomes the filter image the way it is drawn.
// Empty, all-zero, unreadable, or larger-than-the-frame filter images are input errors.
//
// Borders. The padded frame extends beyond every edge by the kernel's extent, and the padded
// size is chosen so the circular FFT convolution never wraps into the kept region. "clamp"
// replicates the edge pixels (a light mask continues beyond the frame, so edges neither darken
// nor brighten); "constant" pads with border_value.
//
// Determinism. Single-threaded FFTW plans made with FFTW_ESTIMATE (never FFTW_MEASURE, whose plan
// choice depends on timing and so can change from run to run) are executed by TBB tasks on
// independent rows and column blocks; every row and block goes through the same plan whatever
// the thread count or partition (rows are paired by index, never by task), so frames are
// bit-identical for any number of threads. FFTW's SIMD codelets depend on the CPU, so two
// machines with different vector units may differ in the last bits (far below the 1e-4 tolerance).
//
// Channels. Channels equal to an earlier one, bit for bit, are blurred once and copied (grey
// frames cost one channel). The distinct ones are paired into one complex transform of a + i b
// (the kernel is real, so that is the blur of a plus i times the blur of b); one left over goes
// alone. Which channels are equal is found while the rows are transformed; apply() first assumes
// the previous frame's grouping and transforms the rows again in the frame where that was wrong,
// so a frame's result depends on that frame alone. A grey frame is bit-identical to the 1-channel
// blur of its plane; a channel in a pair differs from it by rounding only (< 1e-6 on [0, 1]).
//
// Cost. About two complex 2-D FFTs of the padded size per pair of distinct channels, and the same
// for a channel alone (its rows go through the complex plan two at a time). At 1920x1080, radius
// 25, padded to 2048x1152, on a shared 2-vCPU Xeon VM (CPU time of the timing thread, min of 5,
// load average ~4 from other builds; benchmarks/RESULTS.md): one channel 11 ms on one thread,
// 6-7 ms on two; three distinct channels 41-43 ms on one thread, 23 ms on two; four 30 ms on
// two; a grey 3-channel frame 10 ms on two (the previous design, same conditions: 15.7, 9.0, 60,
// 30, -, 15.5 ms). The column gather and the frame's own reads and writes are bound by memory
// bandwidth. Memory: one spectrum array of the frame's height by nx/2 + 1 complex per real
// unit, by nx per pair (9 and 18 MB at 1080p), on 2 MB pages where the kernel allows, plus the
// kernel's spectrum (9.4 MB of floats for a symmetric kernel, twice that otherwise; half for
// 1-channel frames). FFTW's own threads are not used: their plans may differ with the thread count.
//
// Precision. Single precision (fftwf): on values in [0, 1] the result matches a direct spatial
// convolution within 3e-7 at 1920x1080, radius 25 (bench_blur reports it; tests ask 1e-4).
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
