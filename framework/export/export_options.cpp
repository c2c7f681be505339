#include "framework/export/export_options.h"

#include <cmath>

#include "framework/core/error.h"
#include "framework/core/option_collector.h"
#include "framework/core/option_reader.h"

namespace lp {

std::string metres_per_pixel_problem(double m) {
  return std::isfinite(m) && kMetresPerPixelRange.contains(m) ? "" : std::string(kMetresPerPixelRule);
}

std::string fps_problem(double fps) {
  return std::isfinite(fps) && kExportFpsRange.contains(fps) ? "" : "must be in " + range_text(kExportFpsRange, false);
}

ExportOptions parse_export_options(const Json* block, const std::string& source) {
  ExportOptions o;
  if (!block) return o;
  if (!block->is_object()) fail_input(source, "/export = " + json_excerpt(*block) + ": must be an object");
  o = read_options<ExportOptions>(*block, source, "/export");
  o.fps_given = block->contains("fps");
  return o;
}

std::vector<SectionSpec> export_sections() {
  return collect_sections<ExportOptions>({.id = "export",
                                          .pointer = "/export",
                                          .title = "Export",
                                          .help =
                                              "How `lightplan export` maps the image plane into 3D and what it writes; "
                                              "its flags override these."});
}

}  // namespace lp
