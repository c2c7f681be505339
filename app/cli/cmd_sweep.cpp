// lightplan sweep: runs an experiment definition (docs/experiments.md) as one process per run,
// several at a time on this machine, or one shard / one run at a time for a cluster
// (docs/sweeps.md). Every run writes its own file; DIR/index.h5 is rebuilt from them.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <thread>

#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "framework/core/error.h"
#include "app/sweep/experiment.h"
#include "app/sweep/runner.h"
#include "app/sweep/sweep_index.h"

namespace lp::cli {

namespace fs = std::filesystem;

namespace {

std::string shell_quote(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-./=:,+@%") ==
                        std::string::npos)
    return s;
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

void parse_shard(const std::string& text, int& k, int& n) {
  char tail = 0;
  long long kk = 0, nn = 0;
  if (std::sscanf(text.c_str(), "%lld/%lld%c", &kk, &nn, &tail) != 2)
    fail_input("--shard", "'" + text + "' is not K/N (for example 2/8)");
  if (nn < 1 || nn > 1'000'000) fail_input("--shard", "'" + text + "': N must be in [1, 1000000]");
  if (kk < 1 || kk > nn) fail_input("--shard", "'" + text + "': K must be in 1.." + std::to_string(nn));
  k = static_cast<int>(kk);
  n = static_cast<int>(nn);
}

void print_skipped(const Plan& plan) {
  if (plan.skipped.empty()) return;
  std::fprintf(stderr, "sweep: skipped %zu invalid point%s:\n", plan.skipped.size(),
               plan.skipped.size() == 1 ? "" : "s");
  for (const auto& s : plan.skipped) std::fprintf(stderr, "  %s\n", s.reason.c_str());
}

// The runner's options, its lines shown here: progress on stdout (unless --quiet), problems on stderr.
SweepOptions sweep_options(const Args& args, const Experiment& e, const fs::path& dir, int shard, int shards) {
  SweepOptions o;
  o.dir = dir;
  o.shard = shard;
  o.shards = shards;
  o.only = args.get("run");
  o.progress = [quiet = args.flag_set("quiet")](const std::string& line) {
    if (quiet) return;
    std::printf("%s\n", line.c_str());
    std::fflush(stdout);  // each line as it happens, also into a log file
  };
  o.problem = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  o.jobs = std::max(1, e.threads > 0 ? cores / e.threads : 1);
  if (args.has("jobs")) {
    const long long j = args.get_int("jobs", 1);
    if (j < 1 || j > 4096) fail_input("--jobs", std::to_string(j) + ": must be in [1, 4096]");
    o.jobs = static_cast<int>(j);
  }
  return o;
}

}  // namespace

int cmd_sweep(int argc, char** argv, int first) {
  Args args(
      "sweep",
      "lightplan sweep EXPERIMENT.json [-o DIR] [--jobs N] [--shard K/N | --run ID] [--list | --index-only | --check]",
      "Runs every point of an experiment's grid (times its seeds) as its own `lightplan optimize` or\n"
      "`lightplan animate` process, N at a time, one file per run in DIR/runs/, and keeps DIR/index.h5\n"
      "(a summary table and links to every run file) current. Rerunning skips finished runs and redoes\n"
      "killed, stopped or failed ones. For clusters: --list prints every run and the command that runs\n"
      "it, --shard K/N runs one of N shards, --run ID one run, --index-only rebuilds the index.");
  args.positional("EXPERIMENT.json", "the experiment definition (docs/experiments.md)");
  args.option("output", "DIR", "the sweep folder", "sweeps/NAME in the current folder");
  args.option("jobs", "N", "runs at a time", "cores / threads per run");
  args.option("shard", "K/N", "run only the runs whose position % N == K - 1");
  args.option("run", "ID", "run only the run with this id (see --list)");
  args.flag("list", "print one line per run: its id, a tab, and the command that runs it; run nothing");
  args.flag("index-only", "rebuild DIR/index.h5 from the run files; run nothing");
  args.flag("check", "check that DIR/index.h5 is whole: every finished run it names has its file");
  args.flag("quiet", "print only errors");
  if (!args.parse(argc, argv, first)) return 0;

  const Experiment e = read_experiment(args.pos("EXPERIMENT.json"));
  const fs::path dir =
      fs::absolute(args.has("output") ? fs::path(args.get("output")) : fs::path("sweeps") / e.name).lexically_normal();
  int shard = 1, shards = 1;
  if (args.has("shard")) parse_shard(args.get("shard"), shard, shards);
  if (args.has("shard") && args.has("run")) fail_input("--run", "give --shard or --run, not both");
  const int modes = args.flag_set("list") + args.flag_set("index-only") + args.flag_set("check");
  if (modes > 1) fail_input("sweep", "give at most one of --list, --index-only, --check");

  if (args.flag_set("check")) {
    check_index(dir / "index.h5");
    std::printf("%s: every finished run's file is there\n", (dir / "index.h5").c_str());
    return 0;
  }
  const Plan plan = expand(e);
  if (args.has("run")) {
    const std::string id = args.get("run");
    bool known = false;
    for (const auto& r : plan.runs) known = known || r.id == id;
    if (!known) fail_input("--run", "'" + id + "' is not a run of " + e.path.filename().string() + " (see --list)");
  }
  if (args.flag_set("list")) {
    print_skipped(plan);
    const std::string self = shell_quote(self_executable().string());
    for (const auto& r : plan.runs) {
      if (static_cast<int>(r.position % shards) != shard - 1) continue;
      std::printf("%s\t%s sweep %s -o %s --run %s --quiet\n", r.id.c_str(), self.c_str(),
                  shell_quote(e.path.string()).c_str(), shell_quote(dir.string()).c_str(), r.id.c_str());
    }
    return 0;
  }
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) fail_output(dir.string(), "cannot create the sweep folder: " + ec.message());
  if (args.flag_set("index-only")) {
    const auto rows = rebuild_index(dir, e, plan);
    int finished = 0;
    for (const auto& r : rows) finished += r.info.finished() ? 1 : 0;
    std::printf("index: %s (%d of %zu runs done)\n", (dir / "index.h5").c_str(), finished, rows.size());
    return 0;
  }

  const SweepOptions o = sweep_options(args, e, dir, shard, shards);
  if (!args.flag_set("quiet")) print_skipped(plan);
  return run_sweep(e, plan, o);
}

}  // namespace lp::cli
