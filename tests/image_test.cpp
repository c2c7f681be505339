// Guide loading and image writing. Every image is made here, in a scratch folder.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

#include <OpenImageIO/imageio.h>

#include "framework/core/error.h"
#include "framework/image/guide.h"
#include "framework/image/image_io.h"
#include "tests/support/image_fixtures.h"
#include "tests/support/test_support.h"

namespace lp {
namespace {

namespace fs = std::filesystem;
using test::TempDir;
using test::write_pixels;
using ::testing::HasSubstr;

// The message of the InputError `f` throws, or a failure if it throws nothing or something else.
template <class F>
std::string input_error(F&& f) {
  return test::message_of<InputError>(f);
}

std::vector<float> ramp8(int n) {
  std::vector<float> v(n);
  for (int k = 0; k < n; ++k) v[k] = float(k % 256) / 255.0f;
  return v;
}

double mean(const Image& im) { return std::accumulate(im.data.begin(), im.data.end(), 0.0) / double(im.data.size()); }

// --- reading: formats and channels ------------------------------------------------------------

TEST(ImageGuide, Grey8BitPngKeepsExactLevels) {
  TempDir dir;
  write_pixels(dir / "g.png", 256, 1, 1, ramp8(256));
  const Image g = load_guide_native(dir / "g.png");
  ASSERT_EQ(g.width, 256);
  ASSERT_EQ(g.height, 1);
  ASSERT_EQ(g.channels, 1);
  for (int k = 0; k < 256; ++k) EXPECT_FLOAT_EQ(g.at(k, 0), float(k) / 255.0f) << k;
}

TEST(ImageGuide, RgbBecomesRec709Luminance) {
  TempDir dir;
  // Red, green, blue, (51, 102, 204) and mid grey (128, 128, 128).
  const std::vector<float> px = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0.2f, 0.4f, 0.8f, 128 / 255.f, 128 / 255.f, 128 / 255.f};
  write_pixels(dir / "c.png", 5, 1, 3, px);
  const Image g = load_guide_native(dir / "c.png");
  EXPECT_NEAR(g.at(0, 0), 0.2126, 1e-6);
  EXPECT_NEAR(g.at(1, 0), 0.7152, 1e-6);
  EXPECT_NEAR(g.at(2, 0), 0.0722, 1e-6);
  EXPECT_NEAR(g.at(3, 0), 0.2126 * 0.2 + 0.7152 * 0.4 + 0.0722 * 0.8, 1e-6);  // 0.38636
  EXPECT_EQ(g.at(4, 0), 128 / 255.f);                                         // grey stays exactly grey
}

TEST(ImageGuide, RgbChannelsCanBeChosen) {
  TempDir dir;
  write_pixels(dir / "c.png", 1, 1, 3, {0.2f, 0.4f, 0.8f});
  GuideOptions o;
  o.channel = GuideChannel::Red;
  EXPECT_FLOAT_EQ(load_guide_native(dir / "c.png", o).at(0, 0), 0.2f);
  o.channel = GuideChannel::Green;
  EXPECT_FLOAT_EQ(load_guide_native(dir / "c.png", o).at(0, 0), 0.4f);
  o.channel = GuideChannel::Blue;
  EXPECT_FLOAT_EQ(load_guide_native(dir / "c.png", o).at(0, 0), 0.8f);
}

TEST(ImageGuide, RgbaAlphaChannelAndUnpremultipliedColour) {
  TempDir dir;
  // White with alpha 0, 0.2, 1; black with alpha 0.6.
  write_pixels(dir / "a.png", 4, 1, 4, {1, 1, 1, 0, 1, 1, 1, 51 / 255.f, 1, 1, 1, 1, 0, 0, 0, 153 / 255.f});
  GuideOptions o;
  o.channel = GuideChannel::Alpha;
  const Image a = load_guide_native(dir / "a.png", o);
  EXPECT_FLOAT_EQ(a.at(0, 0), 0.0f);
  EXPECT_FLOAT_EQ(a.at(1, 0), 0.2f);
  EXPECT_FLOAT_EQ(a.at(2, 0), 1.0f);
  EXPECT_FLOAT_EQ(a.at(3, 0), 0.6f);
  // The colour under a transparent pixel is what is stored, not premultiplied to black.
  const Image y = load_guide_native(dir / "a.png");
  EXPECT_FLOAT_EQ(y.at(0, 0), 1.0f);
  EXPECT_FLOAT_EQ(y.at(1, 0), 1.0f);
}

TEST(ImageGuide, GreyAlphaPng) {
  TempDir dir;
  write_pixels(dir / "ga.png", 2, 1, 2, {0.2f, 0.6f, 1.0f, 0.0f});
  GuideOptions o;
  EXPECT_FLOAT_EQ(load_guide_native(dir / "ga.png", o).at(0, 0), 0.2f);
  o.channel = GuideChannel::Alpha;
  EXPECT_FLOAT_EQ(load_guide_native(dir / "ga.png", o).at(0, 0), 0.6f);
  EXPECT_FLOAT_EQ(load_guide_native(dir / "ga.png", o).at(1, 0), 0.0f);
}

TEST(ImageGuide, Png16BitKeepsExactLevels) {
  TempDir dir;
  const std::vector<int> levels = {0, 1, 257, 32767, 40000, 65534, 65535};
  std::vector<float> v;
  for (int k : levels) v.push_back(float(k) / 65535.0f);
  write_pixels(dir / "g16.png", int(v.size()), 1, 1, v, OIIO::TypeUInt16);
  const Image g = load_guide_native(dir / "g16.png");
  for (std::size_t i = 0; i < levels.size(); ++i)
    EXPECT_FLOAT_EQ(g.at(int(i), 0), float(levels[i]) / 65535.0f) << levels[i];
}

std::string palette_png(const std::string& trns = {}) {
  // Red, green, blue, white; rows use the indices in four different orders.
  const std::string plte("\xff\x00\x00\x00\xff\x00\x00\x00\xff\xff\xff\xff", 12);
  const std::vector<std::string> rows = {std::string("\x00\x01\x02\x03", 4), std::string("\x01\x02\x03\x00", 4),
                                         std::string("\x02\x03\x00\x01", 4), std::string("\x03\x00\x01\x02", 4)};
  return test::make_png({4, 4, 8, 3}, rows, plte, trns);
}

TEST(ImageGuide, PalettePngIsExpanded) {
  TempDir dir;
  test::write_bytes(dir / "p.png", palette_png());
  const Image g = load_guide_native(dir / "p.png");
  ASSERT_EQ(g.width, 4);
  ASSERT_EQ(g.height, 4);
  const double lum[4] = {0.2126, 0.7152, 0.0722, 1.0};
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) EXPECT_NEAR(g.at(x, y), lum[(x + y) % 4], 1e-6) << x << "," << y;
}

TEST(ImageGuide, PalettePngTransparencyIsAlpha) {
  TempDir dir;
  test::write_bytes(dir / "p.png", palette_png(std::string("\xff\xff\x80\x00", 4)));
  GuideOptions o;
  o.channel = GuideChannel::Alpha;
  const Image a = load_guide_native(dir / "p.png", o);
  EXPECT_FLOAT_EQ(a.at(0, 0), 1.0f);
  EXPECT_FLOAT_EQ(a.at(2, 0), 128 / 255.f);
  EXPECT_FLOAT_EQ(a.at(3, 0), 0.0f);
}

TEST(ImageGuide, FloatExrIsClamped) {
  TempDir dir;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  write_pixels(dir / "f.exr", 5, 1, 1, {2.5f, -1.0f, 0.25f, 1.0f, nan}, OIIO::TypeFloat);
  const Image g = load_guide_native(dir / "f.exr");
  EXPECT_EQ(g.at(0, 0), 1.0f);
  EXPECT_EQ(g.at(1, 0), 0.0f);
  EXPECT_EQ(g.at(2, 0), 0.25f);
  EXPECT_EQ(g.at(3, 0), 1.0f);
  EXPECT_EQ(g.at(4, 0), 0.0f);
}

TEST(ImageGuide, HalfExrAndTiffAndJpeg) {
  TempDir dir;
  write_pixels(dir / "h.exr", 2, 1, 3, {0.5f, 0.5f, 0.5f, 4.0f, 4.0f, 4.0f}, OIIO::TypeHalf);
  const Image h = load_guide_native(dir / "h.exr");
  EXPECT_EQ(h.at(0, 0), 0.5f);
  EXPECT_EQ(h.at(1, 0), 1.0f);

  write_pixels(dir / "t.tif", 2, 1, 1, {1000 / 65535.f, 1.0f}, OIIO::TypeUInt16);
  EXPECT_FLOAT_EQ(load_guide_native(dir / "t.tif").at(0, 0), 1000 / 65535.f);

  std::vector<float> grey(16 * 16, 0.4f);
  write_pixels(dir / "j.jpg", 16, 16, 1, grey);
  const Image j = load_guide_native(dir / "j.jpg");
  EXPECT_NEAR(mean(j), 0.4, 2.0 / 255);
}

TEST(ImageGuide, InvertAfterChannelSelection) {
  TempDir dir;
  write_pixels(dir / "a.png", 2, 1, 4, {1, 1, 1, 0.2f, 0, 0, 0, 1});
  GuideOptions o;
  o.invert = true;
  EXPECT_FLOAT_EQ(load_guide_native(dir / "a.png", o).at(0, 0), 0.0f);
  EXPECT_FLOAT_EQ(load_guide_native(dir / "a.png", o).at(1, 0), 1.0f);
  o.channel = GuideChannel::Alpha;
  EXPECT_FLOAT_EQ(load_guide_native(dir / "a.png", o).at(0, 0), 0.8f);
  EXPECT_FLOAT_EQ(load_guide_native(dir / "a.png", o).at(1, 0), 0.0f);
}

TEST(ImageGuide, GreenOfGreyImageIsTheGrey) {
  TempDir dir;
  write_pixels(dir / "g.png", 1, 1, 1, {0.2f});
  GuideOptions o;
  o.channel = GuideChannel::Green;
  EXPECT_FLOAT_EQ(load_guide_native(dir / "g.png", o).at(0, 0), 0.2f);
}

TEST(ImageGuide, AlphaOfOpaqueImageIsAnError) {
  TempDir dir;
  write_pixels(dir / "c.png", 1, 1, 3, {0.2f, 0.4f, 0.8f});
  GuideOptions o;
  o.channel = GuideChannel::Alpha;
  const std::string msg = input_error([&] { load_guide_native(dir / "c.png", o); });
  EXPECT_THAT(msg, HasSubstr((dir / "c.png").string()));
  EXPECT_THAT(msg, HasSubstr("no alpha channel"));
}

TEST(ImageGuide, MultiImageTiffUsesTheFirst) {
  TempDir dir;
  const std::string path = (dir / "m.tif").string();
  auto out = OIIO::ImageOutput::create(path);
  ASSERT_TRUE(out && out->supports("multiimage"));
  OIIO::ImageSpec specs[2] = {OIIO::ImageSpec(2, 1, 1, OIIO::TypeUInt8), OIIO::ImageSpec(3, 3, 3, OIIO::TypeUInt8)};
  const float first[2] = {0.2f, 0.4f};
  const std::vector<float> second(27, 1.0f);
  ASSERT_TRUE(out->open(path, 2, specs));
  ASSERT_TRUE(out->write_image(OIIO::TypeFloat, first));
  ASSERT_TRUE(out->open(path, specs[1], OIIO::ImageOutput::AppendSubimage));
  ASSERT_TRUE(out->write_image(OIIO::TypeFloat, second.data()));
  ASSERT_TRUE(out->close());
  const Image g = load_guide_native(path);
  ASSERT_EQ(g.width, 2);
  EXPECT_FLOAT_EQ(g.at(1, 0), 0.4f);
}

TEST(ImageGuide, OrientationMetadataIsApplied) {
  TempDir dir;
  // Stored 3x2 [a b c / d e f]; orientation 6 displays it turned a quarter clockwise:
  // 2x3 [d a / e b / f c].
  const float a = 0.1f, b = 0.2f, c = 0.3f, d = 0.4f, e = 0.5f, f = 0.6f;
  test::write_pixels(dir / "o.tif", 3, 2, 1, {a, b, c, d, e, f}, OIIO::TypeFloat, 6);
  const ImageSize s = probe_image_size(dir / "o.tif");
  EXPECT_EQ(s.width, 2);
  EXPECT_EQ(s.height, 3);
  const Image g = load_guide_native(dir / "o.tif");
  ASSERT_EQ(g.width, 2);
  ASSERT_EQ(g.height, 3);
  EXPECT_EQ(g.data, (std::vector<float>{d, a, e, b, f, c}));
  // The aspect check sees the displayed size.
  EXPECT_EQ(load_guide(dir / "o.tif", 2, 3).data, g.data);
  EXPECT_THROW(load_guide(dir / "o.tif", 3, 2), InputError);
}

TEST(ImageGuide, ProbeReadsTheHeader) {
  TempDir dir;
  write_pixels(dir / "g.png", 30, 20, 1, std::vector<float>(600, 0.5f));
  const ImageSize s = probe_image_size(dir / "g.png");
  EXPECT_EQ(s.width, 30);
  EXPECT_EQ(s.height, 20);
  EXPECT_THAT(input_error([&] { probe_image_size(dir / "g.png", 25); }), HasSubstr("larger than the limit of 25"));
}

TEST(ImageGuide, ParseNames) {
  EXPECT_EQ(parse_guide_channel("alpha", "cfg.json: /guide/channel"), GuideChannel::Alpha);
  EXPECT_EQ(parse_guide_channel("luminance", "x"), GuideChannel::Luminance);
  EXPECT_EQ(parse_aspect_policy("pad", "x"), AspectPolicy::Pad);
  EXPECT_EQ(parse_aspect_policy("refuse", "x"), AspectPolicy::Refuse);
  const std::string m1 = input_error([] { parse_guide_channel("Alpha", "cfg.json: /guide/channel"); });
  EXPECT_THAT(m1, HasSubstr("cfg.json: /guide/channel: \"Alpha\""));
  EXPECT_THAT(m1, HasSubstr("\"luminance\""));
  const std::string m2 = input_error([] { parse_aspect_policy("fit", "cfg.json: /guide/aspect"); });
  EXPECT_THAT(m2, HasSubstr("cfg.json: /guide/aspect: \"fit\""));
  EXPECT_THAT(m2, HasSubstr("\"stretch\""));
}

// --- memory ---------------------------------------------------------------------------------

TEST(ImageGuide, DecodeFromMemoryMatchesFile) {
  TempDir dir;
  std::vector<float> px(7 * 5 * 4);
  for (std::size_t i = 0; i < px.size(); ++i) px[i] = float((i * 37) % 256) / 255.0f;
  for (const char* name : {"m.png", "m.tif", "m.exr"}) {
    write_pixels(dir / name, 7, 5, 4, px, std::string(name) == "m.exr" ? OIIO::TypeHalf : OIIO::TypeUInt8);
    for (GuideChannel c : {GuideChannel::Luminance, GuideChannel::Alpha}) {
      GuideOptions o;
      o.channel = c;
      const Image a = load_guide_native(dir / name, o);
      const Image b = decode_guide(test::read_bytes(dir / name), name, o);
      EXPECT_EQ(b.width, 7);
      EXPECT_EQ(b.height, 5);
      EXPECT_EQ(a.data, b.data) << name;
    }
  }
  test::write_bytes(dir / "p.png", palette_png());
  EXPECT_EQ(decode_guide(palette_png(), "p.png").data, load_guide_native(dir / "p.png").data);
  write_pixels(dir / "j.jpg", 8, 8, 3, std::vector<float>(192, 0.3f));
  EXPECT_EQ(decode_guide(test::read_bytes(dir / "j.jpg"), "j.jpg").data, load_guide_native(dir / "j.jpg").data);
}

TEST(ImageGuideErrors, DecodeFromMemoryRefusesBadBytes) {
  TempDir dir;
  std::vector<float> noise(64 * 64);
  for (std::size_t i = 0; i < noise.size(); ++i) noise[i] = float((i * 7919) % 256) / 255.0f;
  write_pixels(dir / "n.png", 64, 64, 1, noise);
  const std::string bytes = test::read_bytes(dir / "n.png");
  EXPECT_THAT(input_error([&] { decode_guide(bytes.substr(0, bytes.size() / 2), "cut.png"); }), HasSubstr("cut.png: "));
  EXPECT_THAT(input_error([&] { decode_guide("", "empty.png"); }), HasSubstr("empty.png: is empty"));
  EXPECT_THAT(input_error([&] { decode_guide("not an image at all", "junk.png"); }),
              HasSubstr("junk.png: cannot read"));
  EXPECT_THAT(input_error([&] { decode_guide("not an image at all", "noext"); }), HasSubstr("noext: cannot read"));
  GuideOptions small;
  small.max_side = 32;
  EXPECT_THAT(input_error([&] { decode_guide(bytes, "n.png", small); }), HasSubstr("n.png: is 64x64 pixels, larger"));
}

// --- resampling and aspect --------------------------------------------------------------------

TEST(ImageResize, SameSizeIsBitExact) {
  TempDir dir;
  const std::vector<float> v = ramp8(40 * 30);
  write_pixels(dir / "g.png", 40, 30, 1, v);
  EXPECT_EQ(load_guide(dir / "g.png", 40, 30).data, load_guide_native(dir / "g.png").data);
}

TEST(ImageResize, ConstantStaysConstant) {
  TempDir dir;
  for (float c : {0.0f, 0.6f, 1.0f}) {
    write_pixels(dir / "c.png", 60, 40, 1, std::vector<float>(2400, c));
    for (auto [w, h] : {std::pair{30, 20}, std::pair{150, 100}, std::pair{7, 5}}) {
      const Image g = load_guide(dir / "c.png", w, h);
      ASSERT_EQ(g.width, w);
      ASSERT_EQ(g.height, h);
      const float want = std::round(c * 255) / 255;
      // OIIO normalises its filter weights in float: equal to within a few ulps, not bit-exact.
      for (float v : g.data) ASSERT_NEAR(v, want, 1e-5) << w << "x" << h;
    }
  }
}

TEST(ImageResize, GradientMeanIsKept) {
  TempDir dir;
  std::vector<float> v(256 * 64);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 256; ++x) v[y * 256 + x] = float(x) / 255.0f;
  write_pixels(dir / "r.png", 256, 64, 1, v);
  const Image native = load_guide_native(dir / "r.png");
  for (auto [w, h] : {std::pair{64, 16}, std::pair{512, 128}, std::pair{100, 25}}) {
    const Image g = load_guide(dir / "r.png", w, h);
    EXPECT_NEAR(mean(g), mean(native), 2e-3) << w << "x" << h;
    EXPECT_LT(g.at(0, h / 2), g.at(w - 1, h / 2));
  }
}

TEST(ImageResize, ShrinkingFiltersFineDetail) {
  TempDir dir;
  std::vector<float> v(64 * 64);
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) v[y * 64 + x] = float((x + y) % 2);
  write_pixels(dir / "chk.png", 64, 64, 1, v);
  const Image g = load_guide(dir / "chk.png", 16, 16);
  // A point-sampling resize would alias this to all-black or all-white.
  for (int y = 2; y < 14; ++y)
    for (int x = 2; x < 14; ++x) EXPECT_NEAR(g.at(x, y), 0.5, 0.05) << x << "," << y;
}

TEST(ImageResize, RefuseNamesBothSizes) {
  TempDir dir;
  write_pixels(dir / "guide.png", 800, 400, 1, std::vector<float>(800 * 400, 0.5f));
  const std::string msg = input_error([&] { load_guide(dir / "guide.png", 512, 512); });
  EXPECT_THAT(msg, HasSubstr((dir / "guide.png").string() + ": is 800x400 (aspect 2.000)"));
  EXPECT_THAT(msg, HasSubstr("the render size is 512x512 (aspect 1.000)"));
  EXPECT_THAT(msg, HasSubstr("\"stretch\", \"crop\" or \"pad\""));
  EXPECT_EQ(load_guide(dir / "guide.png", 200, 100).width, 200);
  // Within half a pixel in both dimensions counts as the same aspect: 801x400 at 200x100 would
  // be 200.25 wide or 99.9 high.
  write_pixels(dir / "odd.png", 801, 400, 1, std::vector<float>(801 * 400, 0.5f));
  EXPECT_EQ(load_guide(dir / "odd.png", 200, 100).width, 200);
  // 800x400 at 201x100 would be 200 wide: one pixel off.
  EXPECT_THROW(load_guide(dir / "guide.png", 201, 100), InputError);
}

TEST(ImageResize, StretchCropPad) {
  TempDir dir;
  // 40x20: left half black, right half white.
  std::vector<float> v(40 * 20);
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 40; ++x) v[y * 40 + x] = x < 20 ? 0.0f : 1.0f;
  write_pixels(dir / "h.png", 40, 20, 1, v);
  GuideOptions o;

  o.aspect = AspectPolicy::Stretch;
  const Image s = load_guide(dir / "h.png", 30, 30, o);
  EXPECT_EQ(s.width, 30);
  EXPECT_EQ(s.height, 30);
  EXPECT_NEAR(s.at(2, 15), 0.0, 1e-3);
  EXPECT_NEAR(s.at(27, 15), 1.0, 1e-3);

  // Crop at scale 1: the centre 20 columns, no resampling.
  o.aspect = AspectPolicy::Crop;
  const Image c = load_guide(dir / "h.png", 20, 20, o);
  ASSERT_EQ(c.width, 20);
  ASSERT_EQ(c.height, 20);
  for (int x = 0; x < 20; ++x) EXPECT_EQ(c.at(x, 10), x < 10 ? 0.0f : 1.0f) << x;
  const Image c2 = load_guide(dir / "h.png", 10, 10, o);
  EXPECT_EQ(c2.width, 10);
  EXPECT_EQ(c2.height, 10);

  // Pad at scale 1: black bands above and below.
  o.aspect = AspectPolicy::Pad;
  o.invert = true;  // so the image itself is white where it matters: the pad must still be 0
  const Image p = load_guide(dir / "h.png", 40, 40, o);
  ASSERT_EQ(p.height, 40);
  for (int y = 0; y < 40; ++y) {
    const bool inside = y >= 10 && y < 30;
    EXPECT_EQ(p.at(5, y), inside ? 1.0f : 0.0f) << y;
    EXPECT_EQ(p.at(35, y), 0.0f) << y;
  }
  // Pad with shrinking: 20x10 content centred in 20x20.
  const Image p2 = load_guide(dir / "h.png", 20, 20, o);
  ASSERT_EQ(p2.width, 20);
  for (int x = 0; x < 20; ++x) {
    EXPECT_EQ(p2.at(x, 2), 0.0f);
    EXPECT_EQ(p2.at(x, 17), 0.0f);
  }
  EXPECT_NEAR(p2.at(2, 10), 1.0, 1e-3);
}

// --- bad inputs -------------------------------------------------------------------------------

void expect_refused(const fs::path& path, const std::string& what, const GuideOptions& o = {}) {
  const std::string msg = input_error([&] { load_guide(path, 16, 16, o); });
  EXPECT_THAT(msg, HasSubstr(path.string() + ": "));
  EXPECT_THAT(msg, HasSubstr(what));
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  EXPECT_THAT(input_error([&] { probe_image_size(path, o.max_side); }), HasSubstr(path.string()));
}

TEST(ImageGuideErrors, MissingFileAndFolder) {
  TempDir dir;
  expect_refused(dir / "nope.png", "no such file");
  fs::create_directory(dir / "folder.png");
  expect_refused(dir / "folder.png", "is a folder");
}

TEST(ImageGuideErrors, TruncatedPngIsNotAPartialImage) {
  TempDir dir;
  std::vector<float> noise(128 * 128);
  for (std::size_t i = 0; i < noise.size(); ++i) noise[i] = float((i * 7919 + i / 3) % 256) / 255.0f;
  write_pixels(dir / "full.png", 128, 128, 1, noise);
  const std::string bytes = test::read_bytes(dir / "full.png");
  test::write_bytes(dir / "cut.png", bytes.substr(0, bytes.size() / 2));
  const std::string msg = input_error([&] { load_guide_native(dir / "cut.png"); });
  EXPECT_THAT(msg, HasSubstr((dir / "cut.png").string() + ": "));
  EXPECT_THAT(msg, HasSubstr("cannot decode"));
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
}

TEST(ImageGuideErrors, TruncatedJpegAndExr) {
  TempDir dir;
  std::vector<float> noise(64 * 64 * 3);
  for (std::size_t i = 0; i < noise.size(); ++i) noise[i] = float((i * 7919) % 256) / 255.0f;
  for (const char* name : {"n.jpg", "n.exr", "n.tif"}) {
    write_pixels(dir / name, 64, 64, 3, noise, std::string(name) == "n.exr" ? OIIO::TypeHalf : OIIO::TypeUInt8);
    const std::string bytes = test::read_bytes(dir / name);
    const fs::path cut = dir / (std::string("cut-") + name);
    test::write_bytes(cut, bytes.substr(0, bytes.size() / 2));
    const std::string msg = input_error([&] { load_guide_native(cut); });
    EXPECT_THAT(msg, HasSubstr(cut.string() + ": ")) << name;
    EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  }
}

TEST(ImageGuideErrors, GarbageEmptyAndUnknownFormat) {
  TempDir dir;
  test::write_text(dir / "junk.png", "this is not a PNG, just text pretending to be one\n");
  expect_refused(dir / "junk.png", "cannot read as an image");
  test::write_text(dir / "empty.png", "");
  expect_refused(dir / "empty.png", "is empty (0 bytes)");
  test::write_text(dir / "notes.xyz", "hello");
  expect_refused(dir / "notes.xyz", "cannot read as an image");
}

TEST(ImageGuideErrors, OversizedImagesAreRefusedBeforeDecoding) {
  TempDir dir;
  write_pixels(dir / "wide.png", 20000, 1, 1, std::vector<float>(20000, 0.5f));
  expect_refused(dir / "wide.png", "is 20000x1 pixels, larger than the limit of 16384 pixels per side");

  // A header claiming 20000x20000 with almost no data: refused from the header alone.
  test::write_bytes(dir / "huge.png", test::make_png({20000, 20000, 8, 0}, {std::string(20000, '\0')}));
  expect_refused(dir / "huge.png", "is 20000x20000 pixels, larger than the limit");

  write_pixels(dir / "mid.png", 100, 50, 1, std::vector<float>(5000, 0.5f));
  GuideOptions small;
  small.max_side = 64;
  small.aspect = AspectPolicy::Stretch;
  expect_refused(dir / "mid.png", "is 100x50 pixels, larger than the limit of 64 pixels per side", small);
  small.max_side = 100;
  EXPECT_EQ(load_guide(dir / "mid.png", 16, 16, small).width, 16);
}

TEST(ImageGuideErrors, PixelsBeyondTheMemoryBudgetAreRefusedFromTheHeader) {
  TempDir dir;
  // 16384 x 16384 x 5 channels stored, plus what reading takes (20 bytes a pixel), is 6.25 GiB;
  // the file itself is a few hundred bytes.
  test::write_bytes(dir / "deep.tif", test::make_tiff_header(16384, 16384, 5));
  expect_refused(dir / "deep.tif",
                 "is 16384x16384 pixels with 5 channels, which need about 6.2 GiB to read as a guide, "
                 "more than the memory budget of 1.5 GiB (LIGHTPLAN_MEMORY_BUDGET, docs/limits.md)");
  // Under a budget that holds it, allowed, and probing reads only the header.
  test::write_bytes(dir / "rgb.tif", test::make_tiff_header(16384, 16384, 3));
  const ImageSize s = probe_image_size(dir / "rgb.tif", 16384, std::uint64_t{8} << 30);
  EXPECT_EQ(s.width, 16384);
  EXPECT_EQ(s.height, 16384);
}

TEST(ImageGuideErrors, ZeroSizedHeader) {
  TempDir dir;
  test::write_bytes(dir / "zero.png", test::make_png({0, 4, 8, 0}, {}));
  expect_refused(dir / "zero.png", "");
}

// --- writing ----------------------------------------------------------------------------------

Image test_pattern(int channels) {
  Image im(9, 7, channels);
  for (std::size_t i = 0; i < im.data.size(); ++i) im.data[i] = float((i * 53) % 256) / 255.0f;
  return im;
}

Image read_back(const fs::path& path) {
  auto in = OIIO::ImageInput::open(path.string());
  EXPECT_TRUE(in) << OIIO::geterror();
  if (!in) return {};
  OIIO::ImageSpec config;
  const OIIO::ImageSpec& s = in->spec();
  Image im(s.width, s.height, s.nchannels);
  EXPECT_TRUE(in->read_image(0, 0, 0, s.nchannels, OIIO::TypeFloat, im.data.data()));
  return im;
}

TEST(ImageWrite, RoundTrips) {
  TempDir dir;
  struct Case {
    const char* name;
    int channels;
    double tolerance;
    const char* type;
  };
  const Case cases[] = {{"a.png", 1, 0.5 / 255, "uint8"},    {"b.png", 3, 0.5 / 255, "uint8"},
                        {"c.png", 4, 0.5 / 255, "uint8"},    {"d.tif", 3, 0.5 / 65535, "uint16"},
                        {"e.tif", 4, 0.5 / 65535, "uint16"}, {"f.exr", 3, 1e-3, "half"},
                        {"g.exr", 1, 1e-3, "half"}};
  for (const Case& c : cases) {
    const Image im = test_pattern(c.channels);
    // Each format's own values round trip: display values for PNG and TIFF, linear for EXR
    // (display values are decoded on their way into an EXR: tests/colour_test.cpp).
    const bool exr = std::string(c.type) == "half";
    write_image(dir / c.name, im, exr ? ColourSpace::Linear : ColourSpace::Srgb);
    auto in = OIIO::ImageInput::open((dir / c.name).string());
    ASSERT_TRUE(in) << c.name;
    EXPECT_EQ(std::string(in->spec().format.c_str()), c.type) << c.name;
    in->close();
    OIIO::ImageSpec config;
    config.attribute("oiio:UnassociatedAlpha", 1);
    in = OIIO::ImageInput::open((dir / c.name).string(), &config);
    ASSERT_TRUE(in);
    Image back(in->spec().width, in->spec().height, in->spec().nchannels);
    ASSERT_EQ(back.channels, c.channels) << c.name;
    ASSERT_EQ(back.width, im.width);
    ASSERT_TRUE(in->read_image(0, 0, 0, back.channels, OIIO::TypeFloat, back.data.data()));
    for (std::size_t i = 0; i < im.data.size(); ++i)
      ASSERT_NEAR(back.data[i], im.data[i], c.tolerance) << c.name << " " << i;
  }
  EXPECT_EQ(test::count_files(dir.path()), 7);  // no temporaries left behind
}

TEST(ImageWrite, JpegAndClamping) {
  TempDir dir;
  Image im(8, 8, 3, 0.5f);
  im.data[0] = 7.0f;
  im.data[1] = -3.0f;
  im.data[2] = std::numeric_limits<float>::quiet_NaN();
  write_image(dir / "c.png", im);
  const Image back = read_back(dir / "c.png");
  EXPECT_EQ(back.data[0], 1.0f);
  EXPECT_EQ(back.data[1], 0.0f);
  EXPECT_EQ(back.data[2], 0.0f);
  write_image(dir / "j.jpg", Image(16, 16, 3, 0.5f));
  EXPECT_NEAR(mean(read_back(dir / "j.jpg")), 0.5, 2.0 / 255);
}

TEST(ImageWrite, MissingFolderLeavesNothing) {
  TempDir dir;
  const fs::path target = dir / "no" / "such" / "out.png";
  const std::string msg = input_error([&] { write_image(target, test_pattern(3)); });
  EXPECT_THAT(msg, HasSubstr(target.string() + ": "));
  EXPECT_THAT(msg, HasSubstr("does not exist"));
  EXPECT_FALSE(fs::exists(dir / "no"));
  EXPECT_EQ(test::count_files(dir.path()), 0);
}

TEST(ImageWrite, UnknownExtensionLeavesOldFile) {
  TempDir dir;
  test::write_text(dir / "out.xyz", "precious");
  const std::string msg = input_error([&] { write_image(dir / "out.xyz", test_pattern(3)); });
  EXPECT_THAT(msg, HasSubstr((dir / "out.xyz").string() + ": unknown image format \".xyz\""));
  EXPECT_EQ(test::read_text(dir / "out.xyz"), "precious");
  EXPECT_EQ(test::count_files(dir.path()), 1);
}

TEST(ImageWrite, FailedWriteLeavesOldFileAndNoTemporary) {
  TempDir dir;
  write_image(dir / "out.png", test_pattern(1));
  const std::string before = test::read_bytes(dir / "out.png");
  // A folder where the temporary would go makes the writer's open fail.
  fs::create_directory(dir / ("out.png.tmp-" + std::to_string(::getpid())));
  EXPECT_EQ(test::message_of<OutputError>([&] { write_image(dir / "out.png", test_pattern(3)); }),
            (dir / "out.png").string() + ": cannot write: Is a directory");
  EXPECT_EQ(test::read_bytes(dir / "out.png"), before);
  EXPECT_EQ(test::count_files(dir.path()), 1);

  // JPEG has no alpha: refused before anything is written.
  write_image(dir / "j.jpg", test_pattern(3));
  const std::string jpeg = test::read_bytes(dir / "j.jpg");
  EXPECT_THAT(input_error([&] { write_image(dir / "j.jpg", test_pattern(4)); }), HasSubstr("alpha"));
  EXPECT_EQ(test::read_bytes(dir / "j.jpg"), jpeg);
}

TEST(ImageWrite, BadImageIsAProgrammingError) {
  TempDir dir;
  EXPECT_THROW(write_image(dir / "x.png", Image(4, 4, 2)), std::invalid_argument);
  EXPECT_THROW(write_image(dir / "x.png", Image()), std::invalid_argument);
  EXPECT_EQ(test::count_files(dir.path()), 0);
}

}  // namespace
}  // namespace lp
