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
#include "framework/pattern/pattern.h"
#include "framework/render/frame_renderer.h"

namespace lp {

using Color = std::array<float, 3>;

struct FrameOptions {
  std::vector<Color> palette;
  std::vector<Color> color_range;  // empty or two colours
  FrameStyle style;
  std::string format = "png";
  std::string name = "frame";
  int start_number = 1;
  std::string preset = "veryfast";
  int crf = 18;

  std::string extension() const { return "." + format; }
};

FrameOptions parse_frame_options(const Json* block, const std::string& source);

// "#rrggbb" or [r, g, b] in [0, 1]; InputError naming `pointer` otherwise.
Color parse_color_json(const Json& v, const std::string& source, const std::string& pointer);

// Gives every instance its palette or range colour (no-op when neither is set).
void apply_colors(Pattern& pattern, const FrameOptions& options, std::uint64_t seed);

}  // namespace lp
