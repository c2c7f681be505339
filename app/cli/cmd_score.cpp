#include <cstdio>

#include "app/cli/commands.h"
#include "app/cli/common_options.h"
#include "app/cli/stderr_warnings.h"
#include "app/jobs/shapes_of.h"
#include "framework/core/error.h"
#include "framework/core/memory_budget.h"
#include "framework/core/json_reader.h"
#include "framework/core/output_file.h"
#include "framework/image/guide.h"
#include "framework/image/image_io.h"
#include "framework/objective/difference_map.h"
#include "framework/objective/mean_abs_difference.h"
#include "framework/pattern/pattern_io.h"
#include "framework/render/shape_loader.h"

namespace lp::cli {

int cmd_score(int argc, char** argv, int first) {
  Args args("score", "lightplan score PATTERN.json --guide G [--diff DIFF.png] [--json] [options]",
            "Scores a pattern against a guide: z = sum |V(guide) - V(render)| / N over the binary white-on-black\n"
            "render, the paper's goal function (0 = identical, 1 = opposite). The guide is resampled to the\n"
            "pattern's size.");
  args.positional("PATTERN.json", "the pattern file");
  args.option("guide", "G", "the guide image");
  add_guide_options(args);
  args.option("diff", "DIFF.png", "also write the difference image (blue: guide only, red: pattern only)");
  args.option("cell-size", "N", "evaluation lattice cell size for the reported g_i range", "32");
  args.flag("json", "print one JSON object instead of text");
  args.flag("force", "overwrite DIFF.png if it exists");
  if (!args.parse(argc, argv, first)) return 0;
  if (!args.has("guide")) fail_input("score", "missing --guide G (see 'lightplan score --help')");
  if (args.has("diff")) check_output_path(args.get("diff"), args.flag_set("force"));
  const long long cell = args.get_int("cell-size", 32);
  if (cell < 1) fail_input("--cell-size", std::to_string(cell) + ": must be >= 1");

  const Pattern pattern = load_pattern(args.pos("PATTERN.json"));
  if (args.has("diff")) {
    std::vector<std::filesystem::path> inputs = pattern_inputs(args.pos("PATTERN.json"), pattern);
    inputs.push_back(args.get("guide"));
    refuse_outputs_over_inputs({args.get("diff")}, inputs);
  }
  check_render_memory(pattern.width, pattern.height, kRenderBytesPerPixel,
                      args.pos("PATTERN.json") + ": the pattern's size");
  const ShapeSet shapes = load_shapes_of(pattern.shapes, args.pos("PATTERN.json"), warn_on_stderr);
  const Image guide = load_guide(args.get("guide"), pattern.width, pattern.height, read_guide_options(args));

  const Activity scoring("scoring " + args.pos("PATTERN.json"));
  MeanAbsDifference objective(guide, shapes);
  const double z = objective.evaluate(pattern);
  RasterScratch raster;
  const auto mask = render_mask(pattern, shapes, raster);
  DifferenceMap map;
  map.compute(guide, mask);
  const CellIndices cells = compute_cell_indices(map, pattern, static_cast<int>(cell));
  double gmin = 0, gmax = 0;
  if (!cells.lattice.empty()) {
    gmin = *std::min_element(cells.lattice.begin(), cells.lattice.end());
    gmax = *std::max_element(cells.lattice.begin(), cells.lattice.end());
  }
  std::size_t covered = 0;
  for (auto m : mask) covered += m;
  if (args.has("diff")) {
    make_output_folders({args.get("diff")});
    write_image(args.get("diff"), difference_picture(guide, mask));
  }

  if (args.flag_set("json")) {
    Json j = {
        {"z", z},
        {"pixels", mask.size()},
        {"covered_pixels", covered},
        {"instances", pattern.instances.size()},
        {"width", pattern.width},
        {"height", pattern.height},
        {"lattice",
         {{"cell_size", cell}, {"columns", cells.columns}, {"rows", cells.rows}, {"g_min", gmin}, {"g_max", gmax}}}};
    std::printf("%s\n", j.dump().c_str());
  } else {
    std::printf("z = %.6f  (%zu pixels, %zu covered, %zu instances; lattice g in [%.3f, %.3f])\n", z, mask.size(),
                covered, pattern.instances.size(), gmin, gmax);
  }
  return 0;
}

}  // namespace lp::cli
