// lightplan studio: serves the studio page (app/studio) on this machine and prints its URL.
// Ctrl-C stops every job the way it stops `lightplan optimize` (run files closed as "stopped"),
// then the server.
#include <malloc.h>
#include <spawn.h>
#include <sys/wait.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <thread>

#include "app/cli/args.h"
#include "app/cli/commands.h"
#include "app/studio/server.h"
#include "app/studio/studio.h"
#include "framework/core/error.h"
#include "framework/core/temporaries.h"
#include "framework/optimize/stop.h"

extern char** environ;

namespace lp::cli {

namespace {

// The desktop's browser, without a shell: the URL is passed as one argument.
void open_browser(const std::string& url) {
  pid_t pid = 0;
  const char* argv[] = {"xdg-open", url.c_str(), nullptr};
  if (posix_spawnp(&pid, "xdg-open", nullptr, nullptr, const_cast<char* const*>(argv), environ) != 0) {
    std::fprintf(stderr, "lightplan: warning: --open: no xdg-open program; open %s yourself\n", url.c_str());
    return;
  }
  std::thread([pid] {
    int status = 0;
    waitpid(pid, &status, 0);
  }).detach();
}

// Set once the server has returned from run(): every worker has finished.
std::atomic<bool> g_served{false};

// SIGTERM or Ctrl-C: the jobs are stopped (run files closed as "stopped") and the server told to
// stop, which waits for every HTTP worker; one held by a client that trickles its request, or by
// a slow handler, would keep the process alive for as long as the client likes. Past the grace
// period nothing a worker holds needs closing (an upload's temporary is removed), so the process
// ends without it.
void stop_within_a_second(studio::Studio& studio, studio::Server& server) {
  std::fprintf(stderr, "lightplan: studio: stopping\n");
  std::thread([] {
    std::this_thread::sleep_for(std::chrono::milliseconds(700));
    if (g_served.load()) return;
    remove_temporaries();
    std::fflush(stdout);
    std::fflush(stderr);
    std::_Exit(0);
  }).detach();
  studio.stop_all();
  server.stop();
}

}  // namespace

int cmd_studio(int argc, char** argv, int first) {
  Args args("studio", "lightplan studio [--workspace DIR] [--port N] [--host ADDR] [--open]",
            "Serves the studio on this machine: a page to set up, run, pause and stop optimizations, preview and\n"
            "render animations, and compare the workspace's runs. Every path it reads or writes is inside the\n"
            "workspace. Everything the page does is a JSON HTTP API (docs/studio.md). Ctrl-C stops the jobs\n"
            "(their run files closed as \"stopped\") and the server.");
  args.option("workspace", "DIR", "the folder the studio reads and writes (and nothing outside it)", ".");
  args.option("port", "N", "the port to listen on (0: any free one)", "8765");
  args.option("host", "ADDR", "the address to listen on; anything but loopback is reachable from other machines",
              "127.0.0.1");
  args.option("max-running", "N", "jobs running at once", "2");
  args.flag("open", "open the page in the desktop's browser");
  if (!args.parse(argc, argv, first)) return 0;

  const long long port = args.get_int("port", 8765);
  if (port < 0 || port > 65535) fail_input("--port", std::to_string(port) + ": must be in [0, 65535]");
  const long long running = args.get_int("max-running", 2);
  if (running < 1 || running > 16) fail_input("--max-running", std::to_string(running) + ": must be in [1, 16]");
    // Two malloc arenas, set before any thread starts: with glibc's default (8 per core) every
    // HTTP worker thread gets an arena of its own, each keeping its high-water mark, and the
    // server's memory rose 14.5 MiB over a 30 s load test beyond what the run itself grows by;
    // with two, by nothing (benchmarks/RESULTS.md, "Studio").
#ifdef M_ARENA_MAX
  mallopt(M_ARENA_MAX, 2);
#endif
  studio::StudioOptions so;
  so.workspace = args.get("workspace", ".");
  so.max_running = static_cast<int>(running);
  studio::Studio studio(so);
  studio::ServerOptions options;
  options.host = args.get("host", "127.0.0.1");
  options.port = static_cast<int>(port);
  if (options.host != "127.0.0.1" && options.host != "::1" && options.host != "localhost")
    std::fprintf(stderr,
                 "lightplan: warning: --host %s: the studio is reachable from other machines, and it has no login\n",
                 options.host.c_str());
  studio::Server server(studio, options);
  server.bind();

  std::signal(SIGPIPE, SIG_IGN);  // a client that left is a failed write, not the end of the studio
  stop_flag().store(false);
  install_stop_signals();
  std::atomic<bool> done{false};
  std::thread watcher([&] {
    while (!done.load() && !stop_flag().load()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (stop_flag().load()) stop_within_a_second(studio, server);
  });
  std::printf("lightplan studio: %s (workspace %s)\n", server.url().c_str(), studio.workspace().root().c_str());
  std::fflush(stdout);
  if (args.flag_set("open")) open_browser(server.url());
  server.run();
  g_served.store(true);
  done.store(true);
  watcher.join();
  studio.stop_all();
  return 0;
}

}  // namespace lp::cli
