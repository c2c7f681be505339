// The README's main job: optimize the bundled guide, animate the result into an MP4, and draw the
// convergence plot, printing where each output went. It runs the same code paths a user would
// (the optimize and animate commands, the analysis script), so the demo cannot drift from them.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "framework/core/error.h"
#include "lightplan/build_info.h"

extern char** environ;

namespace lp::cli {

namespace fs = std::filesystem;

namespace {

// The repository holding experiments/ and analysis/: LIGHTPLAN_HOME, else the source tree this
// binary was built from.
fs::path home() {
  if (const char* h = std::getenv("LIGHTPLAN_HOME"); h && *h) return h;
  return build::source_dir;
}

int run_command(CommandFn fn, std::vector<std::string> args) {
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  return fn(static_cast<int>(args.size()), argv.data(), 2);
}

// Runs a program without a shell; returns its exit code (127 if it could not start).
int spawn(const std::vector<std::string>& args) {
  std::vector<char*> argv;
  std::vector<std::string> copy = args;
  for (auto& a : copy) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid;
  if (posix_spawnp(&pid, argv[0], nullptr, nullptr, argv.data(), environ) != 0) return 127;
  int status = 0;
  if (waitpid(pid, &status, 0) < 0) return 127;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace

int cmd_demo(int argc, char** argv, int first) {
  Args args("demo", "lightplan demo [-o DIR] [--seconds S] [--frames N]",
            "Optimizes the bundled guide (experiments/assets/strokes.png) with triangles, squares and circles,\n"
            "animates the pattern into an MP4, and plots the convergence like the paper's Figure 5.\n"
            "Overwrites the previous demo in DIR.");
  args.option("output", "DIR", "output folder", "out/demo");
  args.option("seconds", "S", "optimization time limit (the run ends sooner once z stops improving)", "20");
  args.option("frames", "N", "animation frames at 30 fps", "150");
  args.option("threads", "N", "worker threads (0: all cores)", "0");
  if (!args.parse(argc, argv, first)) return 0;
  // Absolute, so that no path handed to another program (python) can read as one of its options.
  const fs::path out = fs::absolute(args.get("output", "out/demo"));
  const double seconds = args.get_double("seconds", 20);
  const long long frames = args.get_int("frames", 150);
  if (!(seconds > 0)) fail_input("--seconds", quote_number(seconds) + ": must be > 0");
  if (frames < 1) fail_input("--frames", std::to_string(frames) + ": must be >= 1");
  const std::string threads = std::to_string(args.get_int("threads", 0));
  const fs::path config = fs::absolute(home() / "experiments" / "demo.json");
  if (!fs::exists(config)) fail_input(config.string(), "no such file (set LIGHTPLAN_HOME to the lightplan repository)");
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) fail_input(out.string(), "cannot create the output folder: " + ec.message());

  const auto t0 = std::chrono::steady_clock::now();
  const fs::path run = out / "run.h5";
  std::printf("== 1/3 optimize %s (until converged, at most %.0f s)\n",
              (home() / "experiments/assets/strokes.png").c_str(), seconds);
  std::fflush(stdout);
  int rc = run_command(cmd_optimize, {"lightplan", "optimize", config.string(), "-o", run.string(), "--force",
                                      "--threads", threads, "--max-seconds", std::to_string(seconds)});
  if (rc != 0) return rc;

  std::printf("== 2/3 animate %lld frames\n", frames);
  std::fflush(stdout);
  const fs::path video = out / "demo.mp4";
  rc = run_command(cmd_animate,
                   {"lightplan", "animate", run.string(), config.string(), "--frames", std::to_string(frames), "-o",
                    (out / "frames").string(), "--video", video.string(), "--threads", threads, "--force"});
  if (rc != 0) return rc;

  std::printf("== 3/3 convergence plot\n");
  std::fflush(stdout);
  const fs::path plot = out / "convergence.png";
  const int py = spawn({"/usr/bin/python3", fs::absolute(home() / "analysis" / "convergence.py").string(), run.string(),
                        "-o", plot.string()});
  if (py != 0)
    std::fprintf(stderr,
                 "lightplan: warning: the convergence plot failed (exit %d); it needs Debian's python3-h5py and "
                 "python3-matplotlib\n",
                 py);

  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("\ndemo finished in %.0f s:\n", wall);
  std::printf("  run file          %s\n", run.c_str());
  std::printf("  pattern           %s\n", (out / "run.pattern.json").c_str());
  std::printf("  render            %s\n", (out / "run.png").c_str());
  std::printf("  frames            %s/\n", (out / "frames").c_str());
  std::printf("  video             %s\n", video.c_str());
  if (py == 0) std::printf("  convergence plot  %s\n", plot.c_str());
  return 0;
}

}  // namespace lp::cli
