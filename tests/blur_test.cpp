// The FFT blur against direct spatial convolution, its kernels, and the "blur" block's errors.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>

#include "framework/core/error.h"
#include "framework/core/rng.h"
#include "framework/post/blur.h"
#include "framework/post/blur_reference.h"
#include "tests/support/test_support.h"
#include "tests/support/sanitizers.h"

namespace lp {
namespace {

Image random_image(int w, int h, int c, std::uint64_t seed) {
  Image img(w, h, c);
  Stream rng(seed, 0, 0, Purpose::Test);
  for (auto& v : img.data) v = static_cast<float>(rng.uniform());
  return img;
}

double max_abs_diff(const Image& a, const Image& b) {
  EXPECT_EQ(a.data.size(), b.data.size());
  double m = 0.0;
  for (std::size_t i = 0; i < a.data.size() && i < b.data.size(); ++i)
    m = std::max(m, static_cast<double>(std::fabs(a.data[i] - b.data[i])));
  return m;
}

double fft_vs_direct(const Image& src, const Image& kernel, BorderRule border = {}) {
  Image fft = src;
  SoftShadowBlur blur(src.width, src.height, src.channels, kernel, border);
  blur.apply(fft);
  return max_abs_diff(fft, convolve_direct(src, kernel, border));
}

Json parse(const std::string& text) { return parse_json_text(text, "cfg.json"); }

std::string parse_error(const std::string& text, const std::filesystem::path& base = ".") {
  try {
    parse_blur_options(parse(text), "cfg.json", "/blur", base);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

void write_grey_png(const std::filesystem::path& path, const Image& img) {
  std::vector<unsigned char> px(img.data.size());
  for (std::size_t i = 0; i < px.size(); ++i)
    px[i] = static_cast<unsigned char>(std::lround(std::clamp(img.data[i], 0.0f, 1.0f) * 255.0f));
  auto out = OIIO::ImageOutput::create(path.string());
  ASSERT_TRUE(out);
  OIIO::ImageSpec spec(img.width, img.height, 1, OIIO::TypeDesc::UINT8);
  ASSERT_TRUE(out->open(path.string(), spec));
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::UINT8, px.data()));
  out->close();
}

TEST(Blur, DiskMatchesDirectConvolution) {
  struct Case {
    int w, h, c;
    double radius;
  };
  for (const Case& k :
       {Case{64, 48, 1, 5.0}, Case{97, 61, 3, 7.3}, Case{33, 129, 1, 12.6}, Case{51, 51, 3, 2.2}, Case{200, 13, 1, 4.0},
        Case{17, 17, 3, 8.0}, Case{75, 44, 4, 6.1}, Case{40, 66, 2, 3.5}, Case{23, 90, 4, 9.0}}) {
    const Image src = random_image(k.w, k.h, k.c, static_cast<std::uint64_t>(k.w * 1000 + k.h));
    const Image kernel = disk_kernel(k.radius);
    EXPECT_LE(fft_vs_direct(src, kernel), 1e-4) << k.w << "x" << k.h << "x" << k.c << " r=" << k.radius;
    EXPECT_LE(fft_vs_direct(src, kernel, {BlurBorder::Constant, 0.25f}), 1e-4) << k.w << "x" << k.h << " constant";
  }
}

TEST(Blur, ArbitraryKernelMatchesDirectConvolution) {
  // Asymmetric, odd and even sizes: catches a flipped or off-centre kernel.
  struct Case {
    int w, h, c, kw, kh;
  };
  for (const Case& k : {Case{80, 60, 1, 9, 5}, Case{61, 97, 3, 8, 13}, Case{45, 31, 3, 31, 31}, Case{128, 72, 1, 2, 1},
                        Case{70, 52, 4, 7, 10}, Case{33, 41, 2, 5, 5}}) {
    Image kernel = random_image(k.kw, k.kh, 1, static_cast<std::uint64_t>(k.kw * 31 + k.kh));
    ASSERT_TRUE(normalize_kernel(kernel));
    const Image src = random_image(k.w, k.h, k.c, static_cast<std::uint64_t>(k.w + k.h));
    EXPECT_LE(fft_vs_direct(src, kernel), 1e-4) << k.w << "x" << k.h << " kernel " << k.kw << "x" << k.kh;
    EXPECT_LE(fft_vs_direct(src, kernel, {BlurBorder::Constant, 1.0f}), 1e-4);
  }
}

TEST(Blur, LargeFrameStaysWithinTolerance) {
  LIGHTPLAN_SCALE_TEST_NOT_UNDER_SANITIZERS("a direct convolution of a 640x360 frame as reference");
  for (int channels : {1, 3, 4}) {
    const Image src = random_image(640, 360, channels, 11);
    EXPECT_LE(fft_vs_direct(src, disk_kernel(12.0)), 1e-5) << channels << " channels";
  }
}

TEST(Blur, UnitSumKeepsAConstantImageConstantUpToTheBorders) {
  for (double radius : {3.0, 10.5}) {
    Image img(41, 29, 3, 0.7f);
    SoftShadowBlur blur(img.width, img.height, 3, disk_kernel(radius));
    blur.apply(img);
    for (float v : img.data) EXPECT_NEAR(v, 0.7f, 1e-5);
  }
}

TEST(Blur, ConstantBorderDarkensTheEdges) {
  Image img(40, 40, 1, 1.0f);
  SoftShadowBlur blur(40, 40, 1, disk_kernel(4.0), {BlurBorder::Constant, 0.0f});
  blur.apply(img);
  EXPECT_NEAR(img.at(20, 20), 1.0f, 1e-5);
  EXPECT_LT(img.at(0, 0), 0.5f);
}

TEST(Blur, SingleWhitePixelBecomesTheKernel) {
  Image kernel = random_image(7, 5, 1, 3);
  ASSERT_TRUE(normalize_kernel(kernel));
  Image img(30, 20, 1, 0.0f);
  const int px = 12, py = 9;
  img.at(px, py) = 1.0f;
  SoftShadowBlur blur(30, 20, 1, kernel, {BlurBorder::Constant, 0.0f});
  blur.apply(img);
  for (int y = 0; y < 20; ++y) {
    for (int x = 0; x < 30; ++x) {
      const int kx = x - px + kernel.width / 2, ky = y - py + kernel.height / 2;
      const bool in = kx >= 0 && kx < kernel.width && ky >= 0 && ky < kernel.height;
      EXPECT_NEAR(img.at(x, y), in ? kernel.at(kx, ky) : 0.0f, 1e-6) << x << "," << y;
    }
  }
}

TEST(Blur, TinyRadiusIsTheIdentity) {
  for (double radius : {0.0, 0.3, 0.49}) {
    const Image k = disk_kernel(radius);
    ASSERT_EQ(k.width, 1);
    const Image src = random_image(23, 19, 3, 5);
    Image img = src;
    SoftShadowBlur blur(23, 19, 3, k);
    EXPECT_TRUE(blur.is_identity());
    blur.apply(img);
    EXPECT_EQ(img.data, src.data);
  }
}

TEST(Blur, DiskKernelIsUnitSumSymmetricAndRound) {
  const Image k = disk_kernel(25.0);
  EXPECT_EQ(k.width, 51);
  double sum = 0.0;
  for (float v : k.data) sum += v;
  EXPECT_NEAR(sum, 1.0, 1e-5);
  EXPECT_EQ(k.at(0, 0), 0.0f);           // corner: outside
  EXPECT_EQ(k.at(25, 25), k.at(25, 1));  // centre and a pixel just inside the edge: fully covered
  EXPECT_EQ(k.at(3, 10), k.at(47, 40));  // point symmetry
  EXPECT_EQ(k.at(3, 10), k.at(10, 3));   // diagonal symmetry
}

// Blurs `src` with a fresh SoftShadowBlur inside an arena of `threads` threads.
Image blur_with_threads(const Image& src, const Image& kernel, int threads, BorderRule border = {}) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(threads));
  tbb::task_arena arena(threads);
  Image out = src;
  arena.execute([&] {
    EXPECT_EQ(tbb::this_task_arena::max_concurrency(), threads);
    SoftShadowBlur blur(src.width, src.height, src.channels, kernel, border);
    blur.apply(out);
    Image again = src;
    blur.apply(again);  // a second frame through the same plans gives the same bits
    EXPECT_EQ(again.data, out.data) << threads << " threads, " << src.channels << " channels";
  });
  return out;
}

TEST(Blur, SameResultForAnyThreadCount) {
  // The disk (real spectrum) and an asymmetric kernel (complex spectrum), 1, 3 and 4 channels
  // (real units, a pair and a real unit, two pairs), 1 to 8 threads.
  Image asym = random_image(7, 4, 1, 77);
  ASSERT_TRUE(normalize_kernel(asym));
  for (const Image& kernel : {disk_kernel(9.5), asym}) {
    for (int channels : {1, 3, 4}) {
      const Image src = random_image(300, 200, channels, 9 + static_cast<std::uint64_t>(channels));
      const Image one = blur_with_threads(src, kernel, 1);
      for (int threads : {2, 4, 8})
        EXPECT_EQ(blur_with_threads(src, kernel, threads).data, one.data)
            << channels << " channels, " << threads << " threads";
      EXPECT_LE(max_abs_diff(one, convolve_direct(src, kernel)), 1e-4);
    }
  }
  const Image src = random_image(130, 70, 4, 5);
  const BorderRule constant{BlurBorder::Constant, 0.5f};
  EXPECT_EQ(blur_with_threads(src, disk_kernel(4.0), 1, constant).data,
            blur_with_threads(src, disk_kernel(4.0), 4, constant).data);
}

// A frame whose channel c is a copy of planes[pick[c]].
Image from_planes(const std::vector<Image>& planes, std::initializer_list<int> pick) {
  Image frame(planes[0].width, planes[0].height, static_cast<int>(pick.size()));
  for (std::size_t i = 0; i < planes[0].data.size(); ++i) {
    int c = 0;
    for (int p : pick)
      frame.data[i * pick.size() + static_cast<std::size_t>(c++)] = planes[static_cast<std::size_t>(p)].data[i];
  }
  return frame;
}

TEST(Blur, EqualChannelsAreBlurredOnce) {
  // Equal channels get the same bits; each channel matches the 1-channel blur of its plane (bit
  // for bit when the frame is grey, so it goes through the same real transform; within rounding
  // when two distinct channels share a complex transform).
  const std::vector<Image> planes = {random_image(90, 70, 1, 31), random_image(90, 70, 1, 32),
                                     random_image(90, 70, 1, 33)};
  const Image kernel = disk_kernel(6.5);
  SoftShadowBlur blur1(90, 70, 1, kernel);
  std::vector<Image> single = planes;
  for (Image& p : single) blur1.apply(p);
  auto check = [&](Image frame, std::initializer_list<int> pick, bool bitwise) {
    SoftShadowBlur blur(90, 70, frame.channels, kernel);
    blur.apply(frame);
    const std::vector<int> picks(pick);
    for (std::size_t i = 0; i < planes[0].data.size(); ++i)
      for (std::size_t c = 0; c < picks.size(); ++c) {
        const float got = frame.data[i * picks.size() + c];
        const float want = single[static_cast<std::size_t>(picks[c])].data[i];
        if (bitwise) {
          ASSERT_EQ(got, want) << i << " channel " << c;
        } else {
          ASSERT_NEAR(got, want, 1e-6) << i << " channel " << c;
        }
        for (std::size_t d = 0; d < c; ++d) {
          if (picks[d] == picks[c]) {
            ASSERT_EQ(got, frame.data[i * picks.size() + d]) << i << " channels " << d << ", " << c;
          }
        }
      }
  };
  check(from_planes(planes, {0, 0, 0}), {0, 0, 0}, true);
  check(from_planes(planes, {1, 1, 1, 1}), {1, 1, 1, 1}, true);
  check(from_planes(planes, {0, 1, 0}), {0, 1, 0}, false);
  check(from_planes(planes, {2, 0, 2, 1}), {2, 0, 2, 1}, false);
  check(from_planes(planes, {0, 1, 1, 1}), {0, 1, 1, 1}, false);
}

TEST(Blur, ResultDoesNotDependOnEarlierFrames) {
  // apply() first tries the last frame's grouping of equal channels; a frame must come out the
  // same whatever came before it.
  const std::vector<Image> planes = {random_image(64, 40, 1, 41), random_image(64, 40, 1, 42),
                                     random_image(64, 40, 1, 43)};
  const Image kernel = disk_kernel(3.2);
  const std::vector<Image> frames = {from_planes(planes, {0, 1, 2, 0}), from_planes(planes, {1, 1, 1, 1}),
                                     from_planes(planes, {0, 1, 2, 0}), from_planes(planes, {2, 0, 1, 2}),
                                     from_planes(planes, {0, 0, 1, 1})};
  SoftShadowBlur reused(64, 40, 4, kernel);
  for (std::size_t f = 0; f < frames.size(); ++f) {
    Image a = frames[f], b = frames[f];
    reused.apply(a);
    SoftShadowBlur fresh(64, 40, 4, kernel);
    fresh.apply(b);
    EXPECT_EQ(a.data, b.data) << "frame " << f;
    EXPECT_LE(max_abs_diff(a, convolve_direct(frames[f], kernel)), 1e-4) << "frame " << f;
  }
}

TEST(Blur, FftFriendlySizes) {
  EXPECT_EQ(fft_friendly_size(1970, true), 2048);  // 2^a 3^b within 10% of 2000
  EXPECT_EQ(fft_friendly_size(1130), 1152);
  EXPECT_EQ(fft_friendly_size(1300), 1323);  // 3^3 7^2: 1536 would cost 16% more
  EXPECT_EQ(fft_friendly_size(11), 12);
  EXPECT_EQ(fft_friendly_size(1), 1);
}

TEST(BlurOptions, DiskFromPixelsAndFromSceneUnits) {
  const auto a = parse_blur_options(parse(R"({"distance_px": 400, "theta_deg": 0.5})"), "cfg.json", "/blur", ".");
  EXPECT_EQ(a.kernel, BlurOptions::Kernel::Disk);
  EXPECT_NEAR(a.disk_radius_px, 400 * std::tan(0.5 * M_PI / 180), 1e-12);
  EXPECT_EQ(a.border.mode, BlurBorder::Clamp);
  const auto b =
      parse_blur_options(parse(R"({"distance": 12, "pixel_size": 0.03, "border": "constant", "border_value": 1})"),
                         "cfg.json", "/blur", ".");
  EXPECT_NEAR(b.disk_radius_px, 400 * std::tan(0.5 * M_PI / 180), 1e-9);
  EXPECT_EQ(b.border.mode, BlurBorder::Constant);
  EXPECT_EQ(b.border.value, 1.0f);
  const auto c =
      parse_blur_options(parse(R"({"filter_image": "sun.png", "radius_px": 6})"), "cfg.json", "/blur", "/assets");
  EXPECT_EQ(c.kernel, BlurOptions::Kernel::FilterImage);
  EXPECT_EQ(c.filter_image, std::filesystem::path("/assets/sun.png"));
  EXPECT_EQ(c.filter_radius_px, 6);
}

TEST(BlurOptions, BadValuesNameTheField) {
  EXPECT_EQ(parse_error(R"({"distance_px": 0})"),
            "cfg.json: /blur/distance_px = 0: must be > 0 (pixels from the leaves to the receiving plane)");
  EXPECT_EQ(parse_error(R"({"distance_px": -3})"),
            "cfg.json: /blur/distance_px = -3: must be > 0 (pixels from the leaves to the receiving plane)");
  EXPECT_EQ(parse_error(R"({"distance": 1, "pixel_size": 0})"),
            "cfg.json: /blur/pixel_size = 0: must be > 0 (scene units per pixel)");
  EXPECT_EQ(parse_error(R"({"distance_px": 100, "theta_deg": -0.5})"),
            "cfg.json: /blur/theta_deg = -0.5: must satisfy 0 < theta_deg < 90");
  EXPECT_EQ(parse_error(R"({"distance_px": 100, "radius": 3})")
                .rfind("cfg.json: /blur/radius: unknown key (expected one of:", 0),
            0u);
  EXPECT_EQ(parse_error(R"({})"), "cfg.json: /blur: needs distance_px, distance and pixel_size, or filter_image");
  EXPECT_EQ(parse_error(R"({"distance_px": 100, "distance": 3, "pixel_size": 1})"),
            "cfg.json: /blur/distance_px = 100: give either distance_px or distance and pixel_size, not both");
  EXPECT_EQ(parse_error(R"({"filter_image": "a.png", "distance_px": 3})"),
            "cfg.json: /blur/distance_px = 3: cannot be combined with filter_image (the filter image is the kernel)");
  EXPECT_EQ(parse_error(R"({"distance_px": 100, "border": "wrap"})"),
            "cfg.json: /blur/border = \"wrap\": must be \"clamp\" or \"constant\"");
  EXPECT_EQ(parse_error(R"({"distance_px": 100, "border_value": 1})"),
            "cfg.json: /blur/border_value = 1: is only used with \"border\": \"constant\"");
  EXPECT_EQ(parse_error(R"({"filter_image": "a.png", "radius_px": -1})"),
            "cfg.json: /blur/radius_px = -1: must satisfy 0 <= radius_px <= 16384");
  EXPECT_EQ(parse_error(R"({"distance_px": 1e300})").find("disk radius"), 17u);
}

std::string kernel_error(const BlurOptions& o, int w, int h) {
  try {
    make_blur_kernel(o, w, h);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(BlurOptions, FilterImageFromFile) {
  test::TempDir dir;
  Image sun(9, 9, 1, 0.0f);
  for (int y = 2; y <= 6; ++y)
    for (int x = 3; x <= 5; ++x) sun.at(x, y) = 1.0f;
  write_grey_png(dir / "sun.png", sun);
  const auto native = parse_blur_options(parse(R"({"filter_image": "sun.png"})"), "cfg.json", "/blur", dir.path());
  const Image k = make_blur_kernel(native, 64, 64);
  ASSERT_EQ(k.width, 9);
  EXPECT_NEAR(k.at(4, 4), 1.0f / 15, 1e-6);
  EXPECT_EQ(k.at(0, 0), 0.0f);
  const auto scaled =
      parse_blur_options(parse(R"({"filter_image": "sun.png", "radius_px": 10})"), "cfg.json", "/blur", dir.path());
  const Image k2 = make_blur_kernel(scaled, 64, 64);
  EXPECT_EQ(k2.width, 21);
  EXPECT_EQ(k2.height, 21);
  double sum = 0.0;
  for (float v : k2.data) sum += v;
  EXPECT_NEAR(sum, 1.0, 1e-5);
  const Image src = random_image(70, 50, 3, 21);
  SoftShadowBlur blur(scaled, 70, 50, 3);
  Image img = src;
  blur.apply(img);
  EXPECT_LE(max_abs_diff(img, convolve_direct(src, k2)), 1e-4);
}

TEST(BlurOptions, BadFilterImages) {
  test::TempDir dir;
  write_grey_png(dir / "black.png", Image(5, 5, 1, 0.0f));
  write_grey_png(dir / "big.png", Image(41, 21, 1, 1.0f));
  test::write_text(dir / "junk.png", "not an image at all");
  auto opts = [&](const std::string& block) {
    return parse_blur_options(parse(block), "cfg.json", "/blur", dir.path());
  };
  EXPECT_EQ(kernel_error(opts(R"({"filter_image": "black.png"})"), 64, 64),
            (dir / "black.png").string() + ": filter image is all zero (it would black out the frame)");
  EXPECT_EQ(kernel_error(opts(R"({"filter_image": "big.png"})"), 32, 24),
            (dir / "big.png").string() + ": filter image of 41x21 pixels (as used) is larger than the frame 32x24");
  EXPECT_EQ(kernel_error(opts(R"({"filter_image": "missing.png"})"), 64, 64),
            (dir / "missing.png").string() + ": no such file (the blur filter image)");
  EXPECT_NE(kernel_error(opts(R"({"filter_image": "junk.png"})"), 64, 64), "no error");
  EXPECT_EQ(kernel_error(opts(R"({"distance_px": 2000, "theta_deg": 0.5})"), 16, 16),
            "cfg.json: /blur: blur disk of radius 17.453735581517577 px (35x35 pixels) is larger than the frame 16x16");
}

}  // namespace
}  // namespace lp
