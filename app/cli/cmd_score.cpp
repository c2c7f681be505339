#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include "app/cli/commands.h"
#include "app/cli/common_options.h"
#include "app/cli/stderr_warnings.h"
#include "app/jobs/shapes_of.h"
#include "framework/core/error.h"
#include "framework/core/memory_budget.h"
#include "framework/core/json_document.h"
#include "framework/core/json_reader.h"
#include "framework/core/output_file.h"
#include "framework/image/guide.h"
#include "framework/image/image_io.h"
#include "framework/objective/difference_map.h"
#include "framework/objective/mean_abs_difference.h"
#include "framework/objective/objective_registry.h"
#include "framework/pattern/pattern_io.h"
#include "framework/render/shape_loader.h"
#include "framework/track/quality_text.h"

namespace lp::cli {

namespace {

// --objective: a type alone or its whole block as JSON. in_motion is refused: it scores the
// pattern in the motion of a run's config, which a pattern file does not hold.
ObjectiveConfig objective_of_flag(const std::string& value) {
  const std::size_t first = value.find_first_not_of(" \t");
  const Json block =
      first != std::string::npos && value[first] == '{' ? parse_json_text(value, "--objective") : Json{{"type", value}};
  ObjectiveConfig c = read_objective(block, "--objective", "");
  if (c.type == "in_motion")
    fail_input("--objective",
               "in_motion scores the pattern in a run's motion, which a pattern file does not hold: "
               "`lightplan animate RUN.h5` reports each frame's z");
  return c;
}

// What score reports, in text or as one JSON object.
struct ScoreReport {
  double z = 0.0;  // the paper's
  std::size_t pixels = 0, covered = 0, instances = 0;
  int width = 0, height = 0;
  long long cell = 0;
  int columns = 0, rows = 0;
  double g_min = 0.0, g_max = 0.0;
  const ObjectiveConfig* objective = nullptr;
  double z_objective = 0.0;
  QualityReference reference;
};

void print_report(const ScoreReport& r, bool json) {
  if (json) {
    const Json j = {
        {"z", r.z},
        {"pixels", r.pixels},
        {"covered_pixels", r.covered},
        {"instances", r.instances},
        {"width", r.width},
        {"height", r.height},
        {"lattice",
         {{"cell_size", r.cell}, {"columns", r.columns}, {"rows", r.rows}, {"g_min", r.g_min}, {"g_max", r.g_max}}},
        {"objective",
         {{"type", r.objective->type},
          {"block", r.objective->block},
          {"z", r.z_objective},
          {"reference",
           {{"label", r.reference.label},
            {"value", std::isfinite(r.reference.value) ? Json(r.reference.value) : Json(nullptr)},
            {"proven", r.reference.proven}}}}}};
    std::printf("%s\n", j.dump().c_str());
    return;
  }
  std::printf("z = %.6f  (%zu pixels, %zu covered, %zu instances; lattice g in [%.3f, %.3f])\n", r.z, r.pixels,
              r.covered, r.instances, r.g_min, r.g_max);
  // As optimize's first line says them: "density z = 0.013823 (1.263 z_ht), z_ht = 0.010946 (...)".
  std::printf("%s z = %.6f%s, %s\n", r.objective->type.c_str(), r.z_objective,
              reference_ratio(r.z_objective, r.reference).c_str(), reference_statement(r.reference).c_str());
}

}  // namespace

int cmd_score(int argc, char** argv, int first) {
  Args args("score", "lightplan score PATTERN.json --guide G [--objective O] [--diff DIFF.png] [--json] [options]",
            "Scores a pattern against a guide: z = sum |V(guide) - V(render)| / N over the binary white-on-black\n"
            "render, the paper's goal function (0 = identical, 1 = opposite); and by the objective optimize\n"
            "minimises by default (density: grey read as a density of shapes) or the one --objective names,\n"
            "with its quality reference, as optimize reports them. The guide is resampled to the pattern's\n"
            "size.");
  args.positional("PATTERN.json", "the pattern file");
  args.option("guide", "G", "the guide image");
  add_guide_options(args);
  args.option("diff", "DIFF.png", "also write the difference image (blue: guide only, red: pattern only)");
  args.option("cell-size", "N", "evaluation lattice cell size for the reported g_i range", "32");
  args.option("objective", "O",
              "the objective to score by beside the paper's z: a type (density, mean_abs) or its block as JSON, "
              "{\"type\": \"density\", \"sigma\": 4} (options: `lightplan options objective/density`)",
              kDefaultObjective);
  args.flag("json", "print one JSON object instead of text");
  args.flag("force", "overwrite DIFF.png if it exists");
  if (!args.parse(argc, argv, first)) return 0;
  if (!args.has("guide")) fail_input("score", "missing --guide G (see 'lightplan score --help')");
  if (args.has("diff")) check_output_path(args.get("diff"), args.flag_set("force"));
  const long long cell = args.get_int("cell-size", 32);
  if (cell < 1) fail_input("--cell-size", std::to_string(cell) + ": must be >= 1");
  const ObjectiveConfig objective_config = objective_of_flag(args.get("objective", kDefaultObjective));

  const Pattern pattern = load_pattern(args.pos("PATTERN.json"));
  if (args.has("diff")) {
    std::vector<std::filesystem::path> inputs = pattern_inputs(args.pos("PATTERN.json"), pattern);
    inputs.push_back(args.get("guide"));
    refuse_outputs_over_inputs({args.get("diff")}, inputs);
  }
  check_render_memory(pattern.width, pattern.height, kScoreBytesPerPixel,
                      args.pos("PATTERN.json") + ": the pattern's size");
  const ShapeSet shapes = load_shapes_of(pattern.shapes, args.pos("PATTERN.json"), warn_on_stderr);
  const Image guide = load_guide(args.get("guide"), pattern.width, pattern.height, read_guide_options(args));

  const Activity scoring("scoring " + args.pos("PATTERN.json"));
  ScoreReport report;
  // The paper's z first, its objective gone before the chosen one is made: the two are never held
  // at once (measured peaks: docs/limits.md).
  report.z = MeanAbsDifference(guide, shapes).evaluate(pattern);
  const std::unique_ptr<Objective> chosen = make_objective(objective_config, guide, shapes);
  report.objective = &objective_config;
  report.z_objective = chosen->evaluate(pattern);
  report.reference = chosen->quality_reference();
  RasterScratch raster;
  const auto mask = render_mask(pattern, shapes, raster);
  DifferenceMap map;
  map.compute(guide, mask);
  const CellIndices cells = compute_cell_indices(map, pattern, static_cast<int>(cell));
  if (!cells.lattice.empty()) {
    report.g_min = *std::min_element(cells.lattice.begin(), cells.lattice.end());
    report.g_max = *std::max_element(cells.lattice.begin(), cells.lattice.end());
  }
  for (auto m : mask) report.covered += m;
  if (args.has("diff")) {
    make_output_folders({args.get("diff")});
    write_image(args.get("diff"), difference_picture(guide, mask));
  }
  report.pixels = mask.size();
  report.instances = pattern.instances.size();
  report.width = pattern.width, report.height = pattern.height;
  report.cell = cell, report.columns = cells.columns, report.rows = cells.rows;
  print_report(report, args.flag_set("json"));
  return 0;
}

}  // namespace lp::cli
