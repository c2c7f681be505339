// lightplan options: every config option, from the describe()s the readers use.
#include <cstdio>

#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "app/jobs/option_sections.h"
#include "framework/core/error.h"

namespace lp::cli {

int cmd_options(int argc, char** argv, int first) {
  Args args("options", "lightplan options [SECTION...] [--json | --markdown]",
            "Lists every config option with its type, default, range, unit and meaning, as the readers of\n"
            "optimize, animate and export take them. SECTION is a section's id (config, guide, stop, track,\n"
            "strategy/cell_heuristic, animation, frames, blur, export, ...) or the start of ids (\"strategy\").\n"
            "--json prints the listing for programs: {\"version\": 1, \"sections\": [...]}, described in\n"
            "docs/options.md.");
  args.positional("SECTION", "a section id or the start of some (default: every section)", false);
  args.allow_extra_positionals();
  args.flag("json", "print JSON (docs/options.md describes the format)");
  args.flag("markdown", "print the Markdown tables of docs/options.md");
  if (!args.parse(argc, argv, first)) return 0;
  if (args.flag_set("json") && args.flag_set("markdown"))
    fail_input("options", "--json and --markdown exclude each other");
  std::vector<std::string> ids;
  if (!args.pos("SECTION").empty()) ids.push_back(args.pos("SECTION"));
  for (const auto& e : args.extra()) ids.push_back(e);
  const std::vector<SectionSpec> sections = select_sections(ids);
  std::string text;
  if (args.flag_set("json")) text = sections_json(sections).dump(2) + "\n";
  else if (args.flag_set("markdown")) text = options_markdown(sections);
  else text = options_table(sections);
  std::fwrite(text.data(), 1, text.size(), stdout);
  return 0;
}

}  // namespace lp::cli
