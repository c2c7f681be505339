// lightplan export: a pattern, or every layer of a layered run (optionally animated), as a glTF
// 2.0 scene for DCC tools, and as a point-cloud sequence for Houdini, Blender's Geometry Nodes
// and particle tools (docs/export-format.md); the work is app/jobs/export_job.h, which the
// studio shares.
#include <chrono>
#include <cstdio>

#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "app/cli/stderr_warnings.h"
#include "app/jobs/export_job.h"
#include "framework/core/error.h"
#include "framework/core/temporaries.h"
#include "framework/export/export_options.h"

namespace lp::cli {

namespace fs = std::filesystem;

namespace {

double read_positive(const Args& args, const std::string& flag, std::string (*problem)(double)) {
  const double v = args.get_double(flag, 0.0);
  if (const std::string p = problem(v); !p.empty()) fail_input("--" + flag, quote_number(v) + ": " + p);
  return v;
}

}  // namespace

int cmd_export(int argc, char** argv, int first) {
  Args args(
      "export", "lightplan export (RUN.h5 | PATTERN.json) [CONFIG.json] [--frames N] -o SCENE.glb|SCENE.gltf",
      "Writes the pattern as a glTF 2.0 scene: one mesh per elemental shape, one node per instance (translation,\n"
      "rotation, scale; its colour as a material) and the orthographic camera that reproduces the render; a\n"
      "layered run gives every layer, each a node named after it over its instances (--layer picks one). With\n"
      "--frames N, one animation with a key per frame for every instance. With --points PREFIX, also\n"
      "PREFIX.%04d.csv per frame with Houdini's attribute names (P, orient, pscale, Cd), which\n"
      "scripts/blender_points.py instances in Blender. The 3D frame and the files are described in\n"
      "docs/export-format.md; 'lightplan options export' lists the config's keys.");
  args.positional("INPUT", "the pattern file (PATTERN.json) or the optimizer's run file (RUN.h5)");
  args.positional("CONFIG.json", "a config with an \"export\" block (and \"animation\" for --frames)", false);
  args.option("output", "SCENE", "the scene to write: .glb, or .gltf (buffer embedded, or external: see the config)");
  args.option("frames", "N", "export an animation of N frames");
  args.option("fps", "F", "frames per second of the animation's keys (test_sine motion)", "30");
  args.option("metres-per-pixel", "M", "size of one pixel in the scene, metres", "0.01");
  args.option("points", "PREFIX", "also write the point-cloud sequence PREFIX.%04d.csv (PREFIX = DIR/name)");
  args.option("layer", "NAME", "export only this layer of a layered run (its name or index)");
  args.flag("force", "overwrite existing outputs");
  if (!args.parse(argc, argv, first)) return 0;
  clean_temporaries_on_signals();  // no graceful stop: a signal ends it, leaving no temporary
  const auto t0 = std::chrono::steady_clock::now();

  if (!args.has("output")) fail_input("export", "missing -o SCENE.glb (see 'lightplan export --help')");
  const bool force = args.flag_set("force");
  jobs::ExportRequest request;
  request.input = args.pos("INPUT");
  if (!args.pos("CONFIG.json").empty()) request.config = fs::path(args.pos("CONFIG.json"));
  request.layer = args.get("layer", "");
  request.out = args.get("output");
  request.force = force;
  request.warn = warn_on_stderr;
  if (args.has("metres-per-pixel"))
    request.metres_per_pixel = read_positive(args, "metres-per-pixel", metres_per_pixel_problem);
  if (args.has("fps")) request.fps = read_positive(args, "fps", fps_problem);
  if (args.has("frames")) {
    request.frames = args.get_int("frames", 0);
    if (request.frames < 1 || request.frames > 1'000'000)
      fail_input("--frames", std::to_string(request.frames) + ": must be a frame count in [1, 1000000]");
  }
  if (args.has("points")) request.points = fs::path(args.get("points"));
  const jobs::ExportResult r = jobs::run_export(request);
  std::printf("wrote %s (%zu instances%s, %zu meshes, %zu materials, %lld frame%s%s, %.1f MB)\n", request.out.c_str(),
              r.instances, r.layers > 1 ? (" in " + std::to_string(r.layers) + " layers").c_str() : "", r.meshes,
              r.materials, r.frames, r.frames == 1 ? "" : "s",
              r.animated ? (" at " + quote_number(r.fps) + " fps").c_str() : "", static_cast<double>(r.bytes) / 1e6);
  if (request.points)
    std::printf("wrote %s .. %s (%lld files, %.1f MB)\n", r.first_points.c_str(), r.last_points.c_str(), r.frames,
                static_cast<double>(r.point_bytes) / 1e6);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("export took %.2f s\n", s);
  return 0;
}

}  // namespace lp::cli
