#include <cstdio>

#include "app/cli/commands.h"
#include "app/cli/common_options.h"
#include "app/cli/stderr_warnings.h"
#include "app/jobs/shapes_of.h"
#include "framework/core/error.h"
#include "framework/core/memory_budget.h"
#include "framework/core/output_file.h"
#include "framework/core/temporaries.h"
#include "framework/image/image_io.h"
#include "framework/objective/mean_abs_difference.h"
#include "framework/pattern/pattern_io.h"
#include "framework/render/frame_renderer.h"
#include "framework/render/shape_loader.h"
#include "framework/render/linear_light.h"
#include "framework/render/svg.h"

namespace lp::cli {

namespace fs = std::filesystem;

int cmd_render(int argc, char** argv, int first) {
  Args args("render", "lightplan render PATTERN.json -o OUT.png [options]",
            "Renders a pattern file: antialiased and coloured (each instance's colour over the background, in\n"
            "linear light: PNG, JPEG and TIFF hold sRGB, EXR linear values), or the exact binary white-on-black\n"
            "coverage the optimizer scores with --binary. OUT.svg writes every instance's outline as a path\n"
            "instead (pixel units, the pattern's size; shapes tilted in 3D are projected as the render projects\n"
            "them; shapes that are not flat are refused).");
  args.positional("PATTERN.json", "the pattern file");
  args.option("output", "OUT", "what to write: an image (.png, .jpg, .tif, .exr) or the outlines (.svg)");
  args.flag("binary", "write the binary coverage mask the objective sees (white on black)");
  args.option("background", "R,G,B", "background colour (an SVG has none unless given)", "0,0,0");
  args.option("foreground", "R,G,B", "draw every instance in this colour instead of its own");
  args.option("subsamples", "N", "antialiasing sub-scanlines per pixel row", "4");
  args.flag("force", "overwrite OUT if it exists");
  if (!args.parse(argc, argv, first)) return 0;
  clean_temporaries_on_signals();  // no graceful stop: a signal ends it, leaving no temporary
  if (!args.has("output")) fail_input("render", "missing -o OUT (see 'lightplan render --help')");
  const std::string out = args.get("output");
  check_output_path(out, args.flag_set("force"));

  const Pattern pattern = load_pattern(args.pos("PATTERN.json"));
  refuse_outputs_over_inputs({out}, pattern_inputs(args.pos("PATTERN.json"), pattern));
  check_render_memory(pattern.width, pattern.height, kRenderBytesPerPixel,
                      args.pos("PATTERN.json") + ": the pattern's size");
  const ShapeSet shapes = load_shapes_of(pattern.shapes, args.pos("PATTERN.json"), warn_on_stderr);

  const Activity rendering("rendering " + out);
  if (fs::path(out).extension() == ".svg") {
    SvgStyle style;
    if (args.flag_set("binary")) {
      style.use_instance_colors = false;
      style.background = {0.0f, 0.0f, 0.0f};
    }
    if (args.has("background")) style.background = parse_color(args.get("background"), "--background");
    if (args.has("foreground")) {
      style.use_instance_colors = false;
      style.foreground = parse_color(args.get("foreground"), "--foreground");
    }
    make_output_folders({out});
    write_file_atomic(out, pattern_svg(pattern, shapes, style, args.pos("PATTERN.json")));
    std::printf("wrote %s (%dx%d, %zu instances as paths)\n", out.c_str(), pattern.width, pattern.height,
                pattern.instances.size());
    return 0;
  }
  Image image;
  ColourSpace values = ColourSpace::Srgb;
  if (args.flag_set("binary")) {
    RasterScratch scratch;
    const auto mask = render_mask(pattern, shapes, scratch);
    image = Image(pattern.width, pattern.height, 1);
    for (std::size_t i = 0; i < mask.size(); ++i) image.data[i] = mask[i];
  } else {
    FrameStyle style;
    style.background = parse_color(args.get("background", "0,0,0"), "--background");
    if (args.has("foreground")) {
      style.use_instance_colors = false;
      style.foreground = parse_color(args.get("foreground"), "--foreground");
    }
    const long long sub = args.get_int("subsamples", 4);
    if (sub < 1 || sub > 64) fail_input("--subsamples", std::to_string(sub) + ": must be in [1, 64]");
    style.subsamples = static_cast<int>(sub);
    // As animate's frames: rendered in linear light, written as the format holds colour.
    Pattern linear = pattern;
    to_linear_light(linear);
    FrameRenderer renderer;
    renderer.render(linear, shapes, to_linear_light(style), image);
    values = ColourSpace::Linear;
  }
  make_output_folders({out});
  write_image(out, image, values);
  std::printf("wrote %s (%dx%d, %zu instances)\n", out.c_str(), pattern.width, pattern.height,
              pattern.instances.size());
  return 0;
}

}  // namespace lp::cli
