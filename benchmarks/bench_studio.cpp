// What watching costs the optimizer (issue 15: under 5% of its evaluation rate). One job through
// the studio's server on loopback: the bundled guide at 192x144, one thread, 4,000 iterations (a
// few seconds with local_search, so the clients' set-up is not most of it), with 0 or 10 clients
// each holding the job's event stream and fetching the reference image whenever its version
// changes, as the page does. The counter evals_per_s is the run's
// evaluations over its wall time.
#include <benchmark/benchmark.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <thread>

#include "app/studio/server.h"
#include "app/studio/studio.h"
#include "framework/core/json_reader.h"
// last: see http.h
#include "app/studio/http.h"

namespace {

namespace fs = std::filesystem;
using lp::Json;

void BM_StudioRun(benchmark::State& state) {
  const int clients = static_cast<int>(state.range(0));
  const fs::path ws = fs::temp_directory_path() / ("lightplan-bench-studio-" + std::to_string(::getpid()));
  fs::create_directories(ws / "guides");
  fs::copy_file(fs::path(LIGHTPLAN_SOURCE_DIR) / "experiments/assets/strokes.png", ws / "guides/strokes.png",
                fs::copy_options::overwrite_existing);
  lp::studio::StudioOptions so;
  so.workspace = ws;
  lp::studio::Studio studio(so);
  lp::studio::ServerOptions options;
  options.port = 0;
  lp::studio::Server server(studio, options);
  const int port = server.bind();
  std::thread serving([&] { server.run(); });
  const Json config = {{"guide", "guides/strokes.png"},
                       {"size", {192, 144}},
                       {"seed", 3},
                       {"threads", 1},
                       {"stop", {{"max_seconds", 0}, {"max_iterations", 4000}}},
                       {"track", {{"preview", false}}}};
  double evals = 0, seconds = 0;
  int run = 0;
  for (auto _ : state) {
    lp::studio::ApiRequest start{
        "POST",
        "/api/optimize",
        {},
        Json{{"config", config}, {"output", "runs/" + std::to_string(run++) + ".h5"}, {"force", true}}.dump()};
    const Json job = Json::parse(studio.handle(start).body);
    const std::string id = job["id"];
    std::atomic<bool> done{false};
    std::vector<std::thread> watchers;
    for (int c = 0; c < clients; ++c)
      watchers.emplace_back([&, id] {
        httplib::Client http("127.0.0.1", port);
        std::int64_t version = -1;
        http.Get(("/api/jobs/" + id + "/events").c_str(), [&](const char* data, std::size_t n) {
          const std::string chunk(data, n);
          const auto at = chunk.find("\"reference_version\":");
          if (at != std::string::npos) {
            const std::int64_t v = std::atoll(chunk.c_str() + at + 20);
            if (v != version) {
              version = v;
              httplib::Client image("127.0.0.1", port);
              image.Get(("/api/jobs/" + id + "/reference.png").c_str());
            }
          }
          return !done.load();
        });
      });
    for (;;) {
      const Json s = studio.job_state(*studio.job(id));
      if (s["state"] != "running") {
        const auto& last = studio.job(id);
        std::lock_guard lock(last->mutex);
        evals += static_cast<double>(last->last.evaluations);
        seconds += last->last.wall_s;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    done.store(true);
    for (auto& w : watchers) w.join();
  }
  state.counters["evals_per_s"] = evals / seconds;
  server.stop();
  serving.join();
  std::error_code ec;
  fs::remove_all(ws, ec);
}
BENCHMARK(BM_StudioRun)->Arg(0)->Arg(10)->Iterations(3)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
