// The "blur" block and the kernels it describes (see blur.h for the rules).
#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <numbers>
#include <vector>

#include "framework/core/error.h"
#include "framework/core/input_file.h"
#include "framework/core/option_collector.h"
#include "framework/core/option_reader.h"
#include "framework/image/guide.h"
#include "framework/post/blur.h"

namespace lp {

namespace {

// Largest disk radius and filter radius accepted before the frame size is known; the real bound is
// the frame (make_blur_kernel), this one only keeps the arithmetic far from overflow.
constexpr double kMaxRadiusPx = 16384.0;
// Filter images larger than this are refused before decoding (DESIGN: cap untrusted image sizes).
constexpr int kMaxFilterSide = 8192;

std::string wxh_text(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

// Weights of a separable triangle filter mapping n source samples onto m: linear interpolation when
// enlarging, an area average (triangle as wide as the source footprint) when shrinking, so a
// large sun photo reduced to a few pixels keeps its total light distribution.
struct Taps {
  int first = 0;
  std::vector<double> w;
};

std::vector<Taps> resample_taps(int n, int m) {
  const double scale = static_cast<double>(m) / n;
  const double support = scale < 1.0 ? 1.0 / scale : 1.0;
  std::vector<Taps> taps(static_cast<std::size_t>(m));
  for (int i = 0; i < m; ++i) {
    const double c = (i + 0.5) / scale - 0.5;
    const int lo = static_cast<int>(std::floor(c - support));
    const int hi = static_cast<int>(std::ceil(c + support));
    Taps& t = taps[static_cast<std::size_t>(i)];
    t.first = lo;
    double sum = 0.0;
    for (int j = lo; j <= hi; ++j) {
      const double w = std::max(0.0, 1.0 - std::fabs(j - c) / support);
      t.w.push_back(w);
      sum += w;
    }
    for (double& w : t.w) w /= sum;
  }
  return taps;
}

Image resample(const Image& src, int w, int h) {
  if (src.width == w && src.height == h) return src;
  const auto tx = resample_taps(src.width, w);
  const auto ty = resample_taps(src.height, h);
  // Rows first into double, then columns; edges replicate (the taps may reach past them).
  std::vector<double> tmp(static_cast<std::size_t>(w) * src.height);
  for (int y = 0; y < src.height; ++y) {
    const float* row = src.row(y);
    for (int x = 0; x < w; ++x) {
      const Taps& t = tx[static_cast<std::size_t>(x)];
      double acc = 0.0;
      for (std::size_t k = 0; k < t.w.size(); ++k)
        acc += t.w[k] * row[std::clamp(t.first + static_cast<int>(k), 0, src.width - 1)];
      tmp[static_cast<std::size_t>(y) * w + x] = acc;
    }
  }
  Image out(w, h, 1);
  for (int y = 0; y < h; ++y) {
    const Taps& t = ty[static_cast<std::size_t>(y)];
    for (int x = 0; x < w; ++x) {
      double acc = 0.0;
      for (std::size_t k = 0; k < t.w.size(); ++k)
        acc += t.w[k] *
               tmp[static_cast<std::size_t>(std::clamp(t.first + static_cast<int>(k), 0, src.height - 1)) * w + x];
      out.at(x, y) = static_cast<float>(acc);
    }
  }
  return out;
}

int odd_at_least_one(double v) {
  int n = static_cast<int>(std::lround(v));
  if (n % 2 == 0) n += (v >= n ? 1 : -1);
  return std::max(1, n);
}

}  // namespace

namespace {

// The block's keys as given; parse_blur_options checks which may go together and derives the kernel.
struct BlurBlock {
  double distance_px = 0.0, distance = 0.0, pixel_size = 0.0, theta_deg = 0.5;  // 0: not given
  std::string filter_image;
  int radius_px = -1;
  BorderRule border;

  template <class V>
  void describe(V& v) {
    v.number(
        "distance_px", distance_px, above(0), "d: pixels from the leaves to the receiving plane",
        {.unit = "pixels", .note = "pixels from the leaves to the receiving plane", .absent = "distance / pixel_size"});
    v.number("distance", distance, above(0), "d: scene units from the leaves to the receiving plane (with pixel_size)",
             {.note = "scene units from the leaves to the receiving plane", .absent = "distance_px"});
    v.number("pixel_size", pixel_size, above(0), "scene units per pixel (with distance)",
             {.note = "scene units per pixel", .absent = "distance_px"});
    v.number("theta_deg", theta_deg, open_range(0, 90),
             "theta: the light's angular radius (the sun's is 0.5); disk radius d tan(theta)",
             {.unit = "degrees", .refusal = "must satisfy 0 < theta_deg < 90"});
    v.string("filter_image", filter_image, "an image whose luminance is the kernel, relative to the config's folder",
             {.absent = "a disk of radius d tan(theta)"});
    static_assert(kMaxRadiusPx == 16384.0, "the refusal below states the bound");
    v.integer("radius_px", radius_px, Range{0, kMaxRadiusPx},
              "filter_image: resampled to 2 radius_px + 1 on its long side",
              {.unit = "pixels",
               .refusal = "must satisfy 0 <= radius_px <= 16384",
               .absent = "the filter image at its stored size"});
    v.choice("border", border.mode, {{"clamp", BlurBorder::Clamp}, {"constant", BlurBorder::Constant}},
             "beyond the frame: the edge pixels repeat, or border_value");
    v.number("border_value", border.value, any_value(), "the padding value of \"border\": \"constant\"",
             {.absent = "0, and only with \"border\": \"constant\""});
  }
};

}  // namespace

BlurOptions parse_blur_options(const Json& block, const std::string& source, const std::string& pointer,
                               const std::filesystem::path& base_dir) {
  OptionReader reader(block, source, pointer);
  ObjectReader& r = reader.reader();
  BlurOptions o;
  o.source = source;
  o.pointer = pointer;

  // Which keys may go together, before any value is read.
  const bool has_filter = r.has("filter_image");
  if (has_filter) {
    for (const char* k : {"distance_px", "distance", "pixel_size", "theta_deg"})
      if (r.has(k)) r.fail(k, "cannot be combined with filter_image (the filter image is the kernel)");
  } else {
    if (r.has("radius_px")) r.fail("radius_px", "is only used with filter_image");
    const bool px = r.has("distance_px");
    const bool scene = r.has("distance") || r.has("pixel_size");
    if (px && scene) r.fail("distance_px", "give either distance_px or distance and pixel_size, not both");
    if (!px && !scene)
      fail_input(source, (pointer.empty() ? std::string("the document") : pointer) +
                             ": needs distance_px, distance and pixel_size, or filter_image");
    for (const char* k : {"distance", "pixel_size"})
      if (scene && !r.has(k)) fail_input(source, r.pointer(k) + ": required number is missing");
  }
  BlurBlock b;
  b.describe(reader);

  if (has_filter) {
    o.kernel = BlurOptions::Kernel::FilterImage;
    if (b.filter_image.empty()) r.fail("filter_image", "must name an image file");
    o.filter_image = std::filesystem::path(b.filter_image).is_absolute() ? std::filesystem::path(b.filter_image)
                                                                         : base_dir / b.filter_image;
    o.filter_radius_px = b.radius_px;
  } else {
    const double d_px = r.has("distance_px") ? b.distance_px : b.distance / b.pixel_size;
    o.disk_radius_px = d_px * std::tan(b.theta_deg * std::numbers::pi / 180.0);
    if (!(o.disk_radius_px <= kMaxRadiusPx)) {
      fail_input(source, pointer + ": disk radius d·tan(theta) = " + quote_number(o.disk_radius_px) +
                             " px: must be at most " + quote_number(kMaxRadiusPx));
    }
  }
  if (b.border.mode == BlurBorder::Clamp && r.has("border_value"))
    r.fail("border_value", "is only used with \"border\": \"constant\"");
  o.border = b.border;
  reader.finish();
  return o;
}

std::vector<SectionSpec> blur_sections() {
  return collect_sections<BlurBlock>(
      {.id = "blur",
       .pointer = "/blur",
       .title = "Soft shadows",
       .help =
           "The frames' blur (framework/post/blur.h): a disk of radius d tan(theta), from distance_px or from distance "
           "and pixel_size, or the kernel of a filter image; a layer's blur replaces or removes the root's."});
}

Image disk_kernel(double radius_px) {
  if (!(radius_px >= 0.5)) return Image(1, 1, 1, 1.0f);
  // Pixel j spans [j - 0.5, j + 0.5]: it can touch the disk only while j - 0.5 < radius.
  const int r = static_cast<int>(std::ceil(radius_px + 0.5)) - 1;
  const int side = 2 * r + 1;
  constexpr int kSub = 8;
  const double r2 = radius_px * radius_px;
  Image k(side, side, 1);
  for (int y = 0; y < side; ++y) {
    for (int x = 0; x < side; ++x) {
      int inside = 0;
      for (int sy = 0; sy < kSub; ++sy) {
        const double py = (y - r) - 0.5 + (sy + 0.5) / kSub;
        for (int sx = 0; sx < kSub; ++sx) {
          const double px = (x - r) - 0.5 + (sx + 0.5) / kSub;
          inside += (px * px + py * py <= r2) ? 1 : 0;
        }
      }
      k.at(x, y) = static_cast<float>(inside) / (kSub * kSub);
    }
  }
  normalize_kernel(k);
  return k;
}

bool normalize_kernel(Image& kernel) {
  double sum = 0.0;
  for (float v : kernel.data) sum += v;
  if (!(sum > 0.0) || !std::isfinite(sum)) return false;
  for (float& v : kernel.data) v = static_cast<float>(v / sum);
  return true;
}

Image load_filter_kernel(const std::filesystem::path& path, int radius_px) {
  if (const std::string problem = input_problem(path, "an image file"); !problem.empty())
    fail_input(path.string(), problem + " (the blur filter image)");
  GuideOptions go;
  go.channel = GuideChannel::Luminance;
  go.max_side = kMaxFilterSide;
  Image img = load_guide_native(path, go);
  if (img.width <= 0 || img.height <= 0 || img.data.empty()) fail_input(path.string(), "filter image is empty");
  for (float v : img.data)
    if (!std::isfinite(v) || v < 0.0f) fail_input(path.string(), "filter image has negative or non-finite pixels");
  if (radius_px >= 0) {
    const int side = 2 * radius_px + 1;
    const double aspect = static_cast<double>(img.width) / img.height;
    const int w = aspect >= 1.0 ? side : odd_at_least_one(side * aspect);
    const int h = aspect >= 1.0 ? odd_at_least_one(side / aspect) : side;
    img = resample(img, w, h);
  }
  if (!normalize_kernel(img)) fail_input(path.string(), "filter image is all zero (it would black out the frame)");
  return img;
}

Image make_blur_kernel(const BlurOptions& options, int frame_width, int frame_height) {
  if (options.kernel == BlurOptions::Kernel::FilterImage) {
    Image k = load_filter_kernel(options.filter_image, options.filter_radius_px);
    if (k.width > frame_width || k.height > frame_height) {
      fail_input(options.filter_image.string(), "filter image of " + wxh_text(k.width, k.height) +
                                                    " pixels (as used) is larger than the frame " +
                                                    wxh_text(frame_width, frame_height));
    }
    return k;
  }
  Image k = disk_kernel(options.disk_radius_px);
  if (k.width > frame_width || k.height > frame_height) {
    fail_input(options.source, options.pointer + ": blur disk of radius " + quote_number(options.disk_radius_px) +
                                   " px (" + wxh_text(k.width, k.height) + " pixels) is larger than the frame " +
                                   wxh_text(frame_width, frame_height));
  }
  return k;
}

namespace {

bool smooth(int n, std::initializer_list<int> primes) {
  for (int p : primes)
    while (n % p == 0) n /= p;
  return n == 1;
}

int smallest_smooth(int min_size, bool even, std::initializer_list<int> primes) {
  for (int n = std::max(1, min_size);; ++n)
    if ((!even || n % 2 == 0) && smooth(n, primes)) return n;
}

}  // namespace

int fft_friendly_size(int min_size, bool even) {
  // FFTW runs 2^a 3^b sizes measurably faster per point than ones with factors 5 and 7 (2048x1152
  // took 17 ms against 21 ms for 2000x1134 on the benchmark machine), so they win when they cost
  // at most 10% more points. A pure rule of the size: the plan, hence the result, never varies.
  const int any = smallest_smooth(min_size, even, {2, 3, 5, 7});
  const int fast = smallest_smooth(min_size, even, {2, 3});
  return static_cast<double>(fast) <= 1.1 * any ? fast : any;
}

}  // namespace lp
