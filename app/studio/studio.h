#pragma once
// The studio's JSON API (docs/studio.md), apart from HTTP: the server (server.h) turns each
// request into an ApiRequest and sends back the ApiResponse, so the router and every handler
// can be tested and fuzzed without a socket. handle() never throws: a refused request is a 4xx
// with {"error": "one line"}.
#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "app/studio/memory_ledger.h"
#include "app/studio/job.h"
#include "app/studio/workspace.h"
#include "framework/core/json_reader.h"

namespace lp::studio {

struct StudioOptions {
  std::filesystem::path workspace;
  std::size_t max_body = std::size_t{1} << 20;     // JSON request bodies
  std::size_t max_upload = std::size_t{32} << 20;  // uploaded guides, shapes, configs
  int max_running = 2;                             // jobs at once (0: validate only, start nothing: the fuzzer)
  std::uint64_t memory_budget = 0;                 // shared by every request and job (0: LIGHTPLAN_MEMORY_BUDGET's)
  double memory_wait_s = 10.0;                     // how long a request waits for memory before its 503
  int max_finished = 32;                           // finished jobs kept for the page
};

struct ApiRequest {
  std::string method, path;                        // path decoded, without the query
  std::multimap<std::string, std::string> params;  // the query, decoded
  std::string body;
};

struct ApiResponse {
  int status = 200;
  std::string body;
  std::string content_type = "application/json";
};

ApiResponse json_response(const Json& value, int status = 200);

class Studio {
 public:
  explicit Studio(StudioOptions options);
  ~Studio();  // stops every job and waits for it
  Studio(const Studio&) = delete;
  Studio& operator=(const Studio&) = delete;

  ApiResponse handle(const ApiRequest& request) noexcept;

  const StudioOptions& options() const { return options_; }
  const Workspace& workspace() const { return workspace_; }
  MemoryLedger& memory() { return memory_; }
  // Reserves what a request will allocate, waiting memory_wait_s for room (then a 503).
  MemoryLedger::Hold reserve_for_request(std::uint64_t bytes, const std::string& what) {
    return memory_.reserve(bytes, what,
                           std::chrono::milliseconds(static_cast<long long>(options_.memory_wait_s * 1000)));
  }
  std::shared_ptr<Job> job(const std::string& id) const;  // nullptr if unknown
  // The job's state; with `since`, the curve rows after iteration `since` of layer `since_layer`
  // (-2: every row, the starting pattern's -1 included), thinned evenly to at most kMaxRowsSent.
  static constexpr std::size_t kMaxRowsSent = 2000;
  static constexpr std::int64_t kNoRows = std::numeric_limits<std::int64_t>::min();
  Json job_state(const Job& job, std::int64_t since = kNoRows, std::int32_t since_layer = 0) const;
  void stop_all();

 private:
  ApiResponse route(const ApiRequest& r);
  // api_files.cpp
  ApiResponse info(const ApiRequest& r);
  ApiResponse files(const ApiRequest& r);
  ApiResponse file(const ApiRequest& r);
  ApiResponse upload(const ApiRequest& r);
  ApiResponse save_config(const ApiRequest& r);
  ApiResponse guide(const ApiRequest& r, bool png);
  // api_config.cpp
  ApiResponse options_json(const ApiRequest& r);
  ApiResponse check_config(const ApiRequest& r);
  // api_jobs.cpp
  ApiResponse start_optimize(const ApiRequest& r);
  ApiResponse start_animate(const ApiRequest& r, bool preview);
  ApiResponse jobs(const ApiRequest& r);
  ApiResponse job_request(const ApiRequest& r, const std::vector<std::string>& parts);
  ApiResponse reference_png(Job& job);
  // api_runs.cpp
  ApiResponse runs(const ApiRequest& r);
  ApiResponse run_curve(const ApiRequest& r);
  ApiResponse run_detail(const ApiRequest& r);
  ApiResponse run_pattern_png(const ApiRequest& r);

  void check_capacity() const;  // 429 when max_running jobs run
  // 429 when busy; 409 naming the path when a running job writes one of `files` or `folders`.
  std::shared_ptr<Job> add_job(const std::string& kind, const std::string& output,
                               std::vector<std::filesystem::path> files,
                               std::vector<std::filesystem::path> folders = {});
  // 409 when a running job writes `path` (a file, or inside one of its folders).
  void refuse_if_a_job_writes(const std::filesystem::path& path) const;
  Json body_json(const ApiRequest& r) const;  // the body as a JSON object, or 400
  std::string param(const ApiRequest& r, const std::string& key, const std::string& fallback = "") const;
  std::string required(const ApiRequest& r, const std::string& key) const;

  Json run_summary(const std::filesystem::path& path) const;  // cached while the file is unchanged
  // A run's quality reference (NaN if unknown) and its label ("z_LB", "z_ht").
  double run_z_lb(const std::filesystem::path& path, std::int64_t group) const;
  std::string run_z_label(std::int64_t group) const;

  StudioOptions options_;
  Workspace workspace_;
  MemoryLedger memory_;
  mutable std::mutex jobs_mutex_;
  std::vector<std::shared_ptr<Job>> jobs_;
  int next_id_ = 1;
  mutable std::mutex cache_mutex_;
  mutable std::map<std::string, std::pair<std::int64_t, Json>> run_cache_;
};

}  // namespace lp::studio
