// Colour of every output (issue 16, item 1): EXR holds linear light, unclamped; PNG and TIFF hold
// sRGB and say so in the file; the MP4 is converted with the BT.709 matrix and tagged so.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include <OpenImageIO/imageio.h>

#include "framework/image/colour.h"
#include "framework/image/image_io.h"
#include "framework/pattern/pattern_io.h"
#include "framework/post/video_writer.h"
#include "tests/support/image_fixtures.h"
#include "tests/support/test_support.h"

namespace lp {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

double oetf(double v) { return v <= 0.0031308 ? v * 12.92 : 1.055 * std::pow(v, 1.0 / 2.4) - 0.055; }

TEST(Colour, TransferFunctionsMatchTheStandard) {
  EXPECT_NEAR(srgb_to_linear(128.0f / 255.0f), 0.2158605, 1e-6);  // the issue's #808080
  EXPECT_NEAR(srgb_to_linear(0.04f), 0.04 / 12.92, 1e-9);
  EXPECT_EQ(srgb_to_linear(1.0f), 1.0f);
  EXPECT_EQ(srgb_to_linear(0.0f), 0.0f);
  for (int c = 0; c <= 255; ++c) EXPECT_NEAR(linear_to_srgb(srgb_to_linear(c / 255.0f)), c / 255.0f, 1e-6) << c;
  EXPECT_EQ(linear_to_srgb(3.0f), 1.0f);
  EXPECT_EQ(linear_to_srgb(-1.0f), 0.0f);
}

TEST(Colour, EightBitTableIsTheRoundedCurveEverywhere) {
  // Brute force over a dense sweep and every code's neighbourhood.
  std::vector<float> values;
  for (int i = 0; i <= 200000; ++i) values.push_back(static_cast<float>(i) / 200000.0f);
  for (int c = 0; c < 255; ++c) {
    const float t = srgb_to_linear((c + 0.5f) / 255.0f);
    for (float v = std::nextafter(t, 0.0f), k = 0; k < 3; ++k, v = std::nextafter(v, 1.0f)) values.push_back(v);
  }
  int mismatches = 0;
  for (float v : values) {
    const double exact = 255.0 * oetf(v);
    const int want = static_cast<int>(std::floor(exact + 0.5));
    const int got = linear_to_srgb8(v);
    // Only a value within float rounding of a code boundary may go either way.
    if (got != want && std::abs(exact - std::floor(exact) - 0.5) > 1e-4) ++mismatches;
  }
  EXPECT_EQ(mismatches, 0);
  EXPECT_EQ(linear_to_srgb8(0.0f), 0);
  EXPECT_EQ(linear_to_srgb8(-2.0f), 0);
  EXPECT_EQ(linear_to_srgb8(std::nanf("")), 0);
  EXPECT_EQ(linear_to_srgb8(1.0f), 255);
  EXPECT_EQ(linear_to_srgb8(7.5f), 255);
  EXPECT_EQ(linear_to_srgb8(srgb_to_linear(128.0f / 255.0f)), 128);
}

// The chunk types of a PNG before its first IDAT.
std::vector<std::string> png_chunks(const std::string& bytes) {
  std::vector<std::string> out;
  for (std::size_t at = 8; at + 8 <= bytes.size();) {
    const auto* p = reinterpret_cast<const unsigned char*>(bytes.data() + at);
    const std::size_t n = (std::size_t{p[0]} << 24) | (p[1] << 16) | (p[2] << 8) | p[3];
    out.push_back(bytes.substr(at + 4, 4));
    if (out.back() == "IDAT") break;
    at += 12 + n;
  }
  return out;
}

std::string string_attribute(const fs::path& path, const char* name) {
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) return "unreadable";
  return in->spec().get_string_attribute(name, "(none)");
}

TEST(ColourFiles, PngAndTiffSaySrgbInTheirOwnTagsAndExrSaysLinear) {
  test::TempDir dir;
  const Image im(8, 4, 3, 0.5f);
  for (const char* name : {"a.png", "a.tif", "a.exr"}) write_image(dir / name, im, ColourSpace::Linear);
  const auto chunks = png_chunks(test::read_bytes(dir / "a.png"));
  for (const char* c : {"sRGB", "gAMA", "cHRM"}) EXPECT_THAT(chunks, ::testing::Contains(c)) << c;
  EXPECT_EQ(string_attribute(dir / "a.png", "oiio:ColorSpace"), "sRGB");
  // TIFF: the Exif ColorSpace tag (40961) = 1, sRGB.
  auto tif = OIIO::ImageInput::open((dir / "a.tif").string());
  ASSERT_TRUE(tif);
  EXPECT_EQ(tif->spec().get_int_attribute("Exif:ColorSpace", -1), 1);
  tif.reset();
  EXPECT_EQ(string_attribute(dir / "a.exr", "oiio:ColorSpace"), "Linear");
  auto exr = OIIO::ImageInput::open((dir / "a.exr").string());
  ASSERT_TRUE(exr);
  const OIIO::ParamValue* chroma = exr->spec().find_attribute("chromaticities");
  ASSERT_NE(chroma, nullptr);
  ASSERT_EQ(chroma->type().basetype, OIIO::TypeDesc::FLOAT);
  ASSERT_EQ(chroma->type().numelements() * chroma->type().aggregate, 8u);
  const float* xy = static_cast<const float*>(chroma->data());
  EXPECT_FLOAT_EQ(xy[0], 0.64f);    // BT.709 red
  EXPECT_FLOAT_EQ(xy[7], 0.3290f);  // D65 white
}

std::vector<float> read_floats(const fs::path& path) {
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) return {};
  std::vector<float> v(in->spec().image_pixels() * in->spec().nchannels);
  if (!in->read_image(0, 0, 0, in->spec().nchannels, OIIO::TypeFloat, v.data())) return {};
  return v;
}

TEST(ColourFiles, LinearValuesAreEncodedForPngAndTiffAndKeptUnclampedForExr) {
  test::TempDir dir;
  Image im(2, 1, 3);
  const float grey = srgb_to_linear(128.0f / 255.0f);
  im.data = {grey, grey, grey, 3.5f, 1.0f, 0.0f};
  for (const char* name : {"l.png", "l.tif", "l.exr"}) write_image(dir / name, im, ColourSpace::Linear);
  const auto png = read_floats(dir / "l.png"), tif = read_floats(dir / "l.tif"), exr = read_floats(dir / "l.exr");
  ASSERT_EQ(png.size(), 6u);
  EXPECT_EQ(std::lround(png[0] * 255.0f), 128);
  EXPECT_EQ(png[3], 1.0f);  // an 8-bit file clamps light above white
  EXPECT_NEAR(tif[0], 128.0f / 255.0f, 1.0 / 65535);
  EXPECT_NEAR(exr[0], 0.2159, 1e-3);
  EXPECT_NEAR(exr[3], 3.5, 1e-3);  // half float keeps it
  // Display values (previews, score --diff) are decoded for EXR and written as they are elsewhere.
  const Image display(1, 1, 3, 128.0f / 255.0f);
  write_image(dir / "d.exr", display);
  write_image(dir / "d.png", display);
  EXPECT_NEAR(read_floats(dir / "d.exr")[0], 0.2159, 1e-3);
  EXPECT_EQ(std::lround(read_floats(dir / "d.png")[0] * 255.0f), 128);
}

// A still square covering the frame's centre, in an animation that does not move.
void still_scene(const fs::path& dir, const std::string& frames_block, int squares) {
  std::string instances;
  for (int k = 0; k < squares; ++k)
    instances += std::string(k ? "," : "") +
                 R"({"x": 32, "y": 24, "scale": 30, "rotation": [0, 0, 0], "shape": 0, "color": [1, 1, 1]})";
  test::write_text(dir / "p.json",
                   R"({"width": 64, "height": 48, "shapes": ["builtin:square"], "instances": [)" + instances + "]}");
  test::write_text(dir / "c.json",
                   R"({"animation": {"group": {"major": 0, "minor": 0}, "instance": {"offset": 0, "rotation": 0}},
                                      "frames": )" +
                       frames_block + "}");
}

TEST(ColourCli, ExrFrameOfPaletteGreyHoldsItsLinearLight) {
  test::TempDir dir;
  still_scene(dir.path(), R"({"palette": ["#808080"], "background": "#000000", "format": "exr"})", 1);
  const auto r = test::run_cli(
      {"animate", (dir / "p.json").string(), (dir / "c.json").string(), "--frames", "1", "-o", (dir / "out").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto v = read_floats(dir / "out" / "frame.0001.exr");
  ASSERT_EQ(v.size(), 64u * 48u * 3u);
  const std::size_t centre = (24 * 64 + 32) * 3;
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(v[centre + c], 0.2159, 1e-3);
  EXPECT_EQ(v[0], 0.0f);
  EXPECT_EQ(string_attribute(dir / "out" / "frame.0001.exr", "oiio:ColorSpace"), "Linear");
  // The same frame as PNG is the display value, 128.
  still_scene(dir.path(), R"({"palette": ["#808080"], "format": "png"})", 1);
  ASSERT_EQ(test::run_cli({"animate", (dir / "p.json").string(), (dir / "c.json").string(), "--frames", "1", "-o",
                           (dir / "png").string()})
                .exit_code,
            0);
  const auto p = read_floats(dir / "png" / "frame.0001.png");
  ASSERT_FALSE(p.empty());
  EXPECT_EQ(std::lround(p[centre] * 255.0f), 128);
}

TEST(ColourCli, AddedLightAboveOneSurvivesInExr) {
  test::TempDir dir;
  still_scene(dir.path(), R"({"foreground": "#ffffff", "blend": "add", "format": "exr"})", 3);
  const auto r = test::run_cli(
      {"animate", (dir / "p.json").string(), (dir / "c.json").string(), "--frames", "1", "-o", (dir / "out").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto v = read_floats(dir / "out" / "frame.0001.exr");
  ASSERT_FALSE(v.empty());
  EXPECT_NEAR(v[(24 * 64 + 32) * 3], 3.0, 1e-3);  // three white squares, added
}

struct Rgb {
  int r, g, b;
};

// Solid frames of known colours through VideoWriter with the project's settings, decoded by
// ffmpeg as BT.709 (limited range) back to 8-bit RGB.
std::vector<std::uint8_t> encode_and_decode(const fs::path& dir, const std::vector<Rgb>& colours,
                                            const std::string& matrix, int w, int h) {
  VideoSettings s;
  s.width = w;
  s.height = h;
  {
    VideoWriter video(dir / "c.mp4", s);
    Image frame(w, h, 3);
    std::vector<std::uint8_t> rgb;
    for (const Rgb& c : colours) {
      for (std::size_t i = 0; i < frame.pixel_count(); ++i) {
        frame.data[3 * i] = srgb_to_linear(c.r / 255.0f);
        frame.data[3 * i + 1] = srgb_to_linear(c.g / 255.0f);
        frame.data[3 * i + 2] = srgb_to_linear(c.b / 255.0f);
      }
      to_rgb8(frame, rgb);
      EXPECT_EQ(rgb[0], c.r);  // the frames reach ffmpeg as exactly these sRGB values
      video.write(rgb.data());
    }
    video.finish();
  }
  const fs::path raw = dir / "decoded.rgb";
  const auto r = test::run_program(
      test::find_on_path("ffmpeg"),
      {"-v", "error", "-y", "-i", (dir / "c.mp4").string(), "-vf",
       "scale=in_color_matrix=" + matrix + ":in_range=tv:flags=accurate_rnd+full_chroma_int,format=rgb24", "-f",
       "rawvideo", raw.string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
  const std::string bytes = test::read_bytes(raw);
  return {bytes.begin(), bytes.end()};
}

TEST(ColourVideo, Bt709DecodeGivesBackEveryChannelWithinTwoAndTheTagsSaySo) {
  if (test::find_on_path("ffmpeg").empty() || test::find_on_path("ffprobe").empty())
    GTEST_SKIP() << "no ffmpeg/ffprobe";
  test::TempDir dir;
  std::vector<Rgb> colours = {{239, 71, 111}, {0, 0, 0},     {255, 255, 255}, {128, 128, 128},
                              {255, 0, 0},    {0, 255, 0},   {0, 0, 255},     {255, 255, 0},
                              {0, 255, 255},  {255, 0, 255}, {16, 16, 16},    {235, 235, 235}};
  std::uint32_t x = 12345;  // and some arbitrary ones (a fixed LCG, for the same colours every run)
  for (int k = 0; k < 20; ++k) {
    auto next = [&] { return static_cast<int>((x = x * 1664525u + 1013904223u) >> 24); };
    colours.push_back({next(), next(), next()});
  }
  const int w = 32, h = 16;
  const auto decoded = encode_and_decode(dir.path(), colours, "bt709", w, h);
  ASSERT_EQ(decoded.size(), colours.size() * w * h * 3);
  int worst = 0;
  for (std::size_t f = 0; f < colours.size(); ++f)
    for (int i = 0; i < w * h; ++i) {
      const std::uint8_t* p = &decoded[(f * w * h + i) * 3];
      const int e =
          std::max({std::abs(p[0] - colours[f].r), std::abs(p[1] - colours[f].g), std::abs(p[2] - colours[f].b)});
      worst = std::max(worst, e);
      ASSERT_LE(e, 2) << "colour " << f << " (" << colours[f].r << ", " << colours[f].g << ", " << colours[f].b
                      << ") came back (" << int(p[0]) << ", " << int(p[1]) << ", " << int(p[2]) << ")";
    }
  // The test tells the matrices apart: decoded as BT.601, a saturated colour is far off.
  const auto as601 = encode_and_decode(dir.path(), {{239, 71, 111}}, "bt601", w, h);
  ASSERT_FALSE(as601.empty());
  EXPECT_GT(std::abs(as601[1] - 71), 8);

  const auto probe =
      test::run_program(test::find_on_path("ffprobe"), {"-v", "error", "-select_streams", "v:0", "-show_entries",
                                                        "stream=color_space,color_transfer,color_primaries,color_range",
                                                        "-of", "default=nw=1", (dir / "c.mp4").string()});
  ASSERT_EQ(probe.exit_code, 0) << probe.err;
  for (const char* tag : {"color_space=bt709", "color_transfer=bt709", "color_primaries=bt709", "color_range=tv"})
    EXPECT_THAT(probe.out, HasSubstr(tag));
}

}  // namespace
}  // namespace lp
