#pragma once
// The subcommands of the lightplan program. Each takes (argc, argv, index of its first argument)
// and returns the exit code; bad input throws InputError, which main turns into exit code 2.
#include <string>
#include <vector>

namespace lp::cli {

using CommandFn = int (*)(int argc, char** argv, int first);

struct Command {
  const char* name;
  const char* summary;
  CommandFn run;
};

// The one explicit list, in the order --help shows them (commands.cpp).
const std::vector<Command>& commands();

int cmd_optimize(int argc, char** argv, int first);
int cmd_render(int argc, char** argv, int first);
int cmd_animate(int argc, char** argv, int first);
int cmd_score(int argc, char** argv, int first);
int cmd_export(int argc, char** argv, int first);
int cmd_replay(int argc, char** argv, int first);
int cmd_sweep(int argc, char** argv, int first);
int cmd_demo(int argc, char** argv, int first);
int cmd_options(int argc, char** argv, int first);
int cmd_studio(int argc, char** argv, int first);
int cmd_completion(int argc, char** argv, int first);

}  // namespace lp::cli
