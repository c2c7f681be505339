#pragma once
// The config's "export" block: how `lightplan export` maps the image plane into 3D and what it
// writes. Every key is optional; unknown keys are errors. Command-line flags override it.
//
//   "export": {
//     "metres_per_pixel": 0.01,  m: one pixel is m metres in the scene (a 1920-pixel-wide
//                                render spans 19.2 m); node scales are scale_px * m
//     "fps": 30,                 frame rate of the exported animation's keys (test_sine only:
//                                the "animation" motion runs at the "animation" block's fps)
//     "motion": "animation",     where --frames poses come from: "animation" is the motion
//                                `lightplan animate` renders (the "animation" block);
//                                "test_sine" a closed-form test motion (pose_sequence.h)
//     "buffer": "embedded",      .gltf outputs: "embedded" (base64 data URI) or "external"
//                                (NAME.bin beside NAME.gltf); .glb always holds its buffer
//     "points_start_number": 1   number of the first point-cloud file (PREFIX.0001.csv)
//   }
#include <string>

#include <vector>

#include "framework/core/json_reader.h"
#include "framework/core/option_spec.h"

namespace lp {

enum class ExportMotion { Animation, TestSine };

// The ranges the config and the flags share.
inline constexpr Range kMetresPerPixelRange = open_closed(0, 1e6);
inline constexpr std::string_view kMetresPerPixelRule = "must be a length in metres, > 0 and <= 1e6";
inline constexpr Range kExportFpsRange = open_closed(0, 1000);

struct ExportOptions {
  double metres_per_pixel = 0.01;
  double fps = 30.0;
  bool fps_given = false;  // by the config or a flag (the animation motion refuses it)
  ExportMotion motion = ExportMotion::Animation;
  bool external_bin = false;
  int points_start_number = 1;

  template <class V>
  void describe(V& v) {
    v.number("metres_per_pixel", metres_per_pixel, kMetresPerPixelRange,
             "m: one pixel is m metres in the scene; node scales are scale_px * m",
             {.unit = "m", .refusal = kMetresPerPixelRule});
    v.number("fps", fps, kExportFpsRange,
             "frame rate of the exported keys (test_sine only: the animation motion runs at /animation/fps)",
             {.unit = "frames/s"});
    v.choice("motion", motion, {{"animation", ExportMotion::Animation}, {"test_sine", ExportMotion::TestSine}},
             "where --frames poses come from: the motion `lightplan animate` renders, or a closed-form test motion",
             {.refusal = "'{}': expected \"animation\" or \"test_sine\""});
    v.choice("buffer", external_bin, {{"embedded", false}, {"external", true}},
             ".gltf outputs: a base64 data URI, or NAME.bin beside NAME.gltf (.glb always holds its buffer)",
             {.refusal = "'{}': expected \"embedded\" or \"external\""});
    v.integer("points_start_number", points_start_number, Range{0, 1'000'000'000},
              "number of the first point-cloud file (PREFIX.0001.csv)", {.says_integer = false});
  }
};

// `block` may be null (all defaults). Errors name `source` and the JSON pointer.
ExportOptions parse_export_options(const Json* block, const std::string& source);

// The listing of the "export" block.
std::vector<SectionSpec> export_sections();

// Checks shared by the config and the flags: "" when valid, else what was expected.
std::string metres_per_pixel_problem(double m);
std::string fps_problem(double fps);

}  // namespace lp
