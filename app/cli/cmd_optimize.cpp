// lightplan optimize: the paper's Section 4.1 from the command line.
//
// Outputs, for -o run.h5: run.h5 (the run file, docs/run-file-format.md), run.pattern.json (the
// best pattern), run.png (its render) and run.preview.png (the reference while it runs).
// The flags are written into the config; the rest is app/jobs/optimize_job.h, which the studio
// shares.
#include <unistd.h>

#include <charconv>
#include <cstdio>
#include <filesystem>

#include <tbb/global_control.h>

#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "app/cli/common_options.h"
#include "app/cli/flag_fields.h"
#include "app/cli/stderr_warnings.h"
#include "app/jobs/optimize_job.h"
#include "framework/core/error.h"
#include "framework/core/memory_budget.h"
#include "framework/optimize/config.h"
#include "framework/optimize/stop.h"
#include "strategies/registry.h"

namespace lp::cli {

namespace fs = std::filesystem;

namespace {

// The dedicated flags, written into the config so they are validated like the file's own keys;
// `fields` learns which flag set which field, for the errors.
void apply_flags(const Args& args, Json& doc, FlagFields& fields) {
  for (const auto& s : args.all("set")) {
    apply_override(doc, s);
    fields.add(set_pointer(s), "--set " + s + ": " + set_pointer(s));
  }
  const std::pair<const char*, const char*> dedicated[] = {
      {"guide", "/guide"},     {"strategy", "/strategy/type"},       {"seed", "/seed"},
      {"threads", "/threads"}, {"max-seconds", "/stop/max_seconds"}, {"max-iterations", "/stop/max_iterations"},
      {"size", "/size"}};
  for (const auto& [flag, pointer] : dedicated)
    if (args.has(flag)) fields.add(pointer, std::string("--") + flag + ": " + pointer);
  const std::vector<std::string> shapes = args.all("shapes");
  for (std::size_t k = 0; k < shapes.size(); ++k)
    fields.add("/shapes/" + std::to_string(k), "--shapes: /shapes/" + std::to_string(k));
  if (args.has("guide")) jobs::set_config_guide(doc, args.get("guide"));
  if (args.has("shapes")) jobs::set_config_shapes(doc, args.all("shapes"));
  if (args.has("strategy")) {
    if (doc.contains("strategy") && doc["strategy"].is_array())
      fail_input("--strategy", "the config's \"strategy\" is a list of stages: name each stage's type there");
    if (!doc.contains("strategy") || !doc["strategy"].is_object()) doc["strategy"] = Json::object();
    doc["strategy"]["type"] = args.get("strategy");
  }
  auto stop = [&]() -> Json& {
    if (!doc.contains("stop") || !doc["stop"].is_object()) doc["stop"] = Json::object();
    return doc["stop"];
  };
  if (args.has("seed")) doc["seed"] = parse_seed(args.get("seed"), "--seed");
  if (args.has("threads")) {
    const long long v = args.get_int("threads", 0);
    if (v < 0 || v > 1024) fail_input("--threads", std::to_string(v) + ": must be in [0, 1024] (0: every core)");
    doc["threads"] = v;
  }
  if (args.has("max-seconds")) {
    const double v = args.get_double("max-seconds", 0);
    if (v < 0) fail_input("--max-seconds", quote_number(v) + ": must be >= 0 (0: no limit)");
    stop()["max_seconds"] = v;
  }
  if (args.has("max-iterations")) {
    const long long v = args.get_int("max-iterations", 0);
    if (v < 0) fail_input("--max-iterations", std::to_string(v) + ": must be >= 0 (0: no limit)");
    stop()["max_iterations"] = v;
  }
  if (args.has("size")) {
    const std::string s = args.get("size");
    // from_chars, not sscanf: %d wraps past 2^31 (4294967360x4294967344 read as 64x48).
    int w = 0, h = 0;
    const char* end = s.data() + s.size();
    const auto [after_w, ew] = std::from_chars(s.data(), end, w);
    const bool x = ew == std::errc() && after_w != end && *after_w == 'x';
    const auto [after_h, eh] =
        x ? std::from_chars(after_w + 1, end, h) : std::from_chars_result{end, std::errc::invalid_argument};
    if (!x || eh != std::errc() || after_h != end || w < 1 || h < 1 || w > 16384 || h > 16384)
      fail_input("--size", "'" + s + "' is not WxH with both in [1, 16384]");
    doc["size"] = {w, h};
  }
}

}  // namespace

int cmd_optimize(int argc, char** argv, int first) {
  Args args(
      "optimize", "lightplan optimize [CONFIG.json] [--guide G] [--shapes S...] [options] -o RUN.h5",
      "Fills a guide image with instances of elemental shapes by stochastic optimization: K candidates per\n"
      "iteration evaluated in parallel, by default local_search's one-instance moves (strategies/local_search);\n"
      "--strategy cell_heuristic runs the paper's optimizer exactly. Writes the run file RUN.h5\n"
      "(docs/run-file-format.md), the best pattern RUN.pattern.json and its render RUN.png; RUN.preview.png\n"
      "shows the current reference while it runs. Ctrl-C (SIGINT) or SIGTERM stops it cleanly.\n"
      "Without a config (or with {}) it runs on the defaults; 'lightplan options' lists every key with its default,\n"
      "range and meaning ('lightplan options strategy' the strategies'). A config with \"layers\" "
      "(framework/core/scene_layers.h)\n"
      "optimizes each layer in turn into RUN.h5's /layers/<k> and writes RUN.<layer>.pattern.json per layer;\n"
      "the flags set the root config, which a layer's own keys override.");
  args.positional("CONFIG.json", "the run's config (leave it out, or {}, for the defaults)", false);
  args.option("output", "RUN.h5", "the run file to write");
  args.option("guide", "G", "the guide image (overrides the config's guide path)");
  args.multi("shapes", "S",
             "elemental shapes: builtin:triangle|square|circle|leaf or .gltf .glb .fbx .obj .dae .ply .stl .3ds files");
  args.option("strategy", "NAME", "the strategy type (overrides strategy.type)", kDefaultStrategy);
  args.option("seed", "N", "the run's seed", "1");
  args.option("threads", "N", "worker threads (0: every core)", "0");
  args.repeated("set", "KEY.PATH=VALUE", "override a config value (VALUE as JSON if it parses, else a string)");
  args.option("max-seconds", "S",
              "stop after at most S seconds (0: no limit); sooner once z stops improving (stop.converge)", "60");
  args.option("max-iterations", "N",
              "stop after N iterations (0: no limit; a run given N is never ended by stop.converge)", "0");
  args.option("size", "WxH", "render size (default: the guide fitted within 512 pixels)");
  args.flag("force", "overwrite existing outputs");
  args.flag("quiet", "no progress line");
  if (!args.parse(argc, argv, first)) return 0;
  if (!args.has("output")) fail_input("optimize", "missing -o RUN.h5 (see 'lightplan optimize --help')");

  // Without a config the defaults run, and an error about them names the command.
  const fs::path config_path = args.pos("CONFIG.json");
  Json doc = config_path.empty() ? Json::object() : parse_json_file(config_path);
  if (!doc.is_object()) fail_input(config_path.string(), "the document must be a JSON object");
  FlagFields fields;
  apply_flags(args, doc, fields);
  const bool force = args.flag_set("force");
  jobs::PreparedOptimize job = [&] {
    try {
      return jobs::prepare_optimize(
          {std::move(doc), config_path, args.get("output"), warn_on_stderr, force, args.has("size") ? "--size" : ""});
    } catch (const InputError& e) {
      throw fields.blame(e, jobs::config_source(config_path));
    }
  }();
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(job.threads));

  install_stop_signals();
  const bool quiet = args.flag_set("quiet");
  jobs::OptimizeHooks hooks;
  hooks.interrupt = &stop_flag();
  hooks.quiet = quiet;
  hooks.terminal = ::isatty(STDERR_FILENO) == 1;
  hooks.progress = stderr;
  const bool layered = job.layered;
  const std::size_t count = job.layers.size();
  hooks.on_layer_begin = [&](std::size_t k, const jobs::OptimizeLayer& l) {
    if (layered && !quiet)
      std::fprintf(stderr, "layer %zu/%zu '%s': %s\n", k + 1, count, l.name.c_str(), l.cfg.guide_path.c_str());
  };
  hooks.on_layer_end = [&](std::size_t, const jobs::OptimizeLayer& l, const RunSummary& summary, bool later_skipped) {
    std::printf("%s%s%s\n", layered ? ("layer " + l.name + ": ").c_str() : "", summary.brief().c_str(),
                later_skipped ? " (later layers not run)" : "");
  };
  const Activity optimizing("optimizing into " + job.out.string());
  jobs::run_optimize(job, hooks);
  const fs::path& out = job.out;
  const std::vector<jobs::OptimizeLayer>& layers = job.layers;
  const fs::path& render_out = job.render_out;
  std::string written = out.string();
  for (const jobs::OptimizeLayer& l : layers) written += ", " + l.pattern_out.string();
  std::printf("wrote %s, %s\n", written.c_str(), render_out.c_str());
  return 0;
}

}  // namespace lp::cli
