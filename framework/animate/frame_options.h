#pragma once
// The config's "frames" block: how posed patterns become pictures and files.
//
//   "frames": {
//     "palette": ["#ffd27f", [1, 0.6, 0.2]],  each instance draws one entry (or:)
//     "color_range": ["#ff8800", "#ffee99"],  each instance draws a uniform blend of the two
//                                             (neither: the pattern's own colours are kept)
//     "foreground": "#ffffff",                every instance in this colour instead
//     "background": "#000000",
//     "mask": false,                          true: black shapes on white (shadow masks);
//                                             excludes palette, color_range, fore/background
//     "binary": false,                        true: the binary coverage the objective scores,
//                                             white on black (render --binary); excludes the
//                                             colour and antialiasing keys and a blur
//     "opacity": 1, "blend": "over" | "add",  "add" sums overlapping light (in linear light,
//                                             unclamped: EXR keeps it, 8/16-bit files clip it)
//     "subsamples": 4,                        antialiasing sub-scanlines per pixel row
//     "format": "png" | "exr" | "tif" | "tiff",
//     "name": "frame",                        files are DIR/name.%04d.format
//     "start_number": 1,
//     "preset": "veryfast", "crf": 18         libx264 settings for --video
//   }
//
// Colours are "#rrggbb" or [r, g, b] with components in [0, 1], sRGB display values (frames are
// rendered in linear light from them: docs/animation.md, "Colour"). Instance colour draws come from
// Stream(seed, instance, 0, Purpose::Colour), so they do not depend on the thread count or on
// the other instances.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "framework/core/json_reader.h"
#include "framework/core/option_reader.h"
#include "framework/pattern/pattern.h"
#include "framework/render/frame_renderer.h"

namespace lp {

using Color = std::array<float, 3>;

// "#rrggbb" or [r, g, b] in [0, 1]; InputError naming `pointer` otherwise.
Color parse_color_json(const Json& v, const std::string& source, const std::string& pointer);
// "#rrggbb" when every component is a multiple of 1/255, else [r, g, b].
Json color_json(const Color& c);
// A non-empty list of colours (`exact` of them unless 0).
std::vector<Color> read_color_list(const Json& v, const OptionAt& at, std::size_t exact);

struct FrameOptions {
  std::vector<Color> palette;
  std::vector<Color> color_range;  // empty or two colours
  bool mask = false;
  bool binary = false;  // the frames the fidelity and the visible motion count, pixel for pixel
  FrameStyle style;
  std::string format = "png";
  std::string name = "frame";
  int start_number = 1;
  std::string preset = "veryfast";
  int crf = 18;

  std::string extension() const { return "." + format; }

  // The rules between keys (mask, colourings, the name) are parse_frame_options' own.
  template <class V>
  void describe(V& v) {
    v.custom({.key = "palette",
              .type = OptionType::Array,
              .default_value = Json(),
              .help = "colours: each instance draws one entry (\"#rrggbb\" or [r, g, b] in [0, 1])",
              .absent = "none"},
             [&](const Json& j, const OptionAt& at) { palette = read_color_list(j, at, 0); });
    v.custom({.key = "color_range",
              .type = OptionType::Array,
              .default_value = Json(),
              .help = "two colours: each instance draws a uniform blend of them",
              .absent = "none"},
             [&](const Json& j, const OptionAt& at) { color_range = read_color_list(j, at, 2); });
    v.boolean("mask", mask, "black shapes on white (shadow masks); excludes the colour keys");
    v.boolean("binary", binary,
              "the binary coverage the objective scores, white on black (as render --binary): the frames the "
              "fidelity and the visible motion count; excludes the colour keys, mask, opacity, blend, subsamples "
              "and a blur");
    v.custom({.key = "foreground",
              .type = OptionType::String,
              .default_value = Json(),
              .help = "every instance in this colour",
              .absent = "the palette's, the range's or the pattern's own colours"},
             [&](const Json& j, const OptionAt& at) {
               if (!palette.empty() || !color_range.empty())
                 at.fail("cannot be combined with a palette or color_range");
               style.foreground = parse_color_json(j, at.source(), at.pointer());
               style.use_instance_colors = false;
             });
    v.custom(
        {.key = "background",
         .type = OptionType::String,
         .default_value = color_json(style.background),
         .help = "the frame's colour behind the shapes"},
        [&](const Json& j, const OptionAt& at) { style.background = parse_color_json(j, at.source(), at.pointer()); });
    v.number("opacity", style.opacity, open_closed(0, 1), "of every instance");
    v.choice("blend", style.blend, {{"over", Blend::Over}, {"add", Blend::Add}},
             "\"add\" sums overlapping light, clamped");
    v.integer("subsamples", style.subsamples, Range{1, 64}, "antialiasing sub-scanlines per pixel row",
              {.says_integer = false});
    v.choice("format", format, {"png", "exr", "tif", "tiff"}, "frame file format");
    v.string("name", name, "files are DIR/name.%04d.format");
    v.integer("start_number", start_number, Range{0, 100'000'000}, "number of the first frame file",
              {.says_integer = false});
    v.choice(
        "preset", preset,
        {"ultrafast", "superfast", "veryfast", "faster", "fast", "medium", "slow", "slower", "veryslow"},
        "libx264 preset of --video",
        {.refusal =
             "must be a libx264 preset: ultrafast, superfast, veryfast, faster, fast, medium, slow, slower, veryslow"});
    v.integer("crf", crf, Range{0, 51}, "libx264 constant rate factor of --video (lower: better)",
              {.says_integer = false});
  }
};

FrameOptions parse_frame_options(const Json* block, const std::string& source);

// The listing of the "frames" block.
std::vector<SectionSpec> frames_sections();

// Gives every instance its palette or range colour (no-op when neither is set).
void apply_colors(Pattern& pattern, const FrameOptions& options, std::uint64_t seed);

}  // namespace lp
