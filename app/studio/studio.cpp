#include "app/studio/studio.h"

#include <algorithm>
#include <chrono>

#include "app/studio/api_error.h"
#include "framework/core/error.h"
#include "framework/core/memory_budget.h"

namespace lp::studio {

namespace fs = std::filesystem;

namespace {

std::vector<std::string> split_path(const std::string& path) {
  std::vector<std::string> parts;
  std::size_t at = 1;
  while (at <= path.size()) {
    const std::size_t next = std::min(path.find('/', at), path.size());
    parts.push_back(path.substr(at, next - at));
    at = next + 1;
  }
  return parts;
}

}  // namespace

ApiResponse json_response(const Json& value, int status) {
  ApiResponse r;
  r.status = status;
  // Strings from files (a config's text, a run's attributes) may hold bytes that are not UTF-8.
  r.body = value.dump(-1, ' ', false, Json::error_handler_t::replace);
  return r;
}

Studio::Studio(StudioOptions options)
    : options_(std::move(options)), workspace_(options_.workspace),
      memory_(options_.memory_budget ? options_.memory_budget : memory_budget()) {}

Studio::~Studio() { stop_all(); }

void Studio::stop_all() {
  std::vector<std::shared_ptr<Job>> all;
  {
    std::lock_guard lock(jobs_mutex_);
    all = jobs_;
  }
  for (auto& j : all) {
    j->stop.store(true);
    j->gate.release();
  }
  for (auto& j : all)
    if (j->thread.joinable()) j->thread.join();
}

std::shared_ptr<Job> Studio::job(const std::string& id) const {
  std::lock_guard lock(jobs_mutex_);
  for (const auto& j : jobs_)
    if (j->id == id) return j;
  return nullptr;
}

void Studio::check_capacity() const {
  std::lock_guard lock(jobs_mutex_);
  const auto running = std::count_if(jobs_.begin(), jobs_.end(), [](const auto& j) { return j->running(); });
  if (running >= options_.max_running)
    refuse(429, options_.max_running == 0 ? "this studio starts no jobs"
                                          : std::to_string(running) + " jobs are running: stop one or wait");
}

namespace {

bool inside_folder(const fs::path& path, const fs::path& folder) {
  const auto [end, at] = std::mismatch(folder.begin(), folder.end(), path.begin(), path.end());
  return end == folder.end();
}

// The first of `files` and `folders` that `j` writes too, or "".
fs::path shared_path(const Job& j, const std::vector<fs::path>& files, const std::vector<fs::path>& folders) {
  for (const fs::path& f : files) {
    if (std::find(j.files.begin(), j.files.end(), f) != j.files.end()) return f;
    for (const fs::path& d : j.folders)
      if (inside_folder(f, d)) return f;
  }
  for (const fs::path& d : folders) {
    for (const fs::path& f : j.files)
      if (inside_folder(f, d)) return f;
    for (const fs::path& e : j.folders)
      if (inside_folder(d, e) || inside_folder(e, d)) return d;
  }
  return {};
}

}  // namespace

void Studio::refuse_if_a_job_writes(const fs::path& path) const {
  std::lock_guard lock(jobs_mutex_);
  for (const auto& j : jobs_)
    if (j->running() && !shared_path(*j, {path}, {}).empty())
      refuse(409, workspace_.relative(path) + ": a running job writes it");
}

std::shared_ptr<Job> Studio::add_job(const std::string& kind, const std::string& output, std::vector<fs::path> files,
                                     std::vector<fs::path> folders) {
  check_capacity();
  std::lock_guard lock(jobs_mutex_);
  for (const auto& j : jobs_) {
    if (!j->running()) continue;
    if (j->output == output) refuse(409, output + ": a running job writes it");
    const fs::path shared = shared_path(*j, files, folders);
    if (!shared.empty()) refuse(409, workspace_.relative(shared) + ": a running job writes it (job " + j->id + ")");
  }
  // Finished jobs beyond the cap go, oldest first (their threads have ended).
  for (auto it = jobs_.begin(); it != jobs_.end() && static_cast<int>(jobs_.size()) >= options_.max_finished;) {
    if ((*it)->running()) {
      ++it;
      continue;
    }
    if ((*it)->thread.joinable()) (*it)->thread.join();
    it = jobs_.erase(it);
  }
  auto j = std::make_shared<Job>();
  j->id = std::to_string(next_id_++);
  j->kind = kind;
  j->output = output;
  j->files = std::move(files);
  j->folders = std::move(folders);
  j->started_s = std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
  jobs_.push_back(j);
  return j;
}

Json Studio::body_json(const ApiRequest& r) const {
  if (r.body.size() > options_.max_body)
    refuse(413, "request body of " + std::to_string(r.body.size()) + " bytes: the limit is " +
                    std::to_string(options_.max_body));
  Json doc;
  try {
    doc = parse_json_text(r.body, "request body");
  } catch (const InputError& e) {
    refuse(400, e.what());
  }
  if (!doc.is_object()) refuse(400, "request body: expected a JSON object");
  return doc;
}

std::string Studio::param(const ApiRequest& r, const std::string& key, const std::string& fallback) const {
  const auto it = r.params.find(key);
  return it == r.params.end() ? fallback : it->second;
}

std::string Studio::required(const ApiRequest& r, const std::string& key) const {
  const auto it = r.params.find(key);
  if (it == r.params.end()) refuse(400, "missing query parameter '" + key + "'");
  return it->second;
}

ApiResponse Studio::route(const ApiRequest& r) {
  const bool get = r.method == "GET", post = r.method == "POST";
  if (!get && !post) refuse(405, r.method + ": the API takes GET and POST");
  const std::string& p = r.path;
  // Decoded from %00: a name cut at it would answer for another ("no job '").
  if (p.find('\0') != std::string::npos) refuse(400, "URL path with a NUL character (%00): refused");
  struct Route {
    const char* path;
    bool post;
    ApiResponse (Studio::*handler)(const ApiRequest&);
  };
  static const Route routes[] = {
      {"/api/info", false, &Studio::info},
      {"/api/options", false, &Studio::options_json},
      {"/api/files", false, &Studio::files},
      {"/api/file", false, &Studio::file},
      {"/api/upload", true, &Studio::upload},
      {"/api/config/save", true, &Studio::save_config},
      {"/api/config/check", true, &Studio::check_config},
      {"/api/optimize", true, &Studio::start_optimize},
      {"/api/jobs", false, &Studio::jobs},
      {"/api/runs", false, &Studio::runs},
      {"/api/runs/curve", false, &Studio::run_curve},
      {"/api/runs/detail", false, &Studio::run_detail},
      {"/api/runs/pattern.png", false, &Studio::run_pattern_png},
  };
  for (const Route& route : routes)
    if (p == route.path) {
      if (post != route.post) refuse(405, p + ": use " + (route.post ? "POST" : "GET"));
      return (this->*route.handler)(r);
    }
  if (p == "/api/guide" || p == "/api/guide.png") {
    if (!get) refuse(405, p + ": use GET");
    return guide(r, p == "/api/guide.png");
  }
  if (p == "/api/animate" || p == "/api/preview") {
    if (!post) refuse(405, p + ": use POST");
    return start_animate(r, p == "/api/preview");
  }
  const std::vector<std::string> parts = split_path(p);
  if (parts.size() >= 3 && parts[0] == "api" && parts[1] == "jobs") return job_request(r, parts);
  refuse(404, p + ": no such API path (docs/studio.md lists them)");
}

ApiResponse Studio::handle(const ApiRequest& r) noexcept {
  try {
    try {
      return route(r);
    } catch (const ApiError& e) {
      return json_response({{"error", workspace_.strip(e.what())}}, e.status());
    } catch (const InputError& e) {
      return json_response({{"error", workspace_.strip(e.what())}}, 400);
    } catch (const OutputError& e) {
      return json_response({{"error", workspace_.strip(e.what())}}, 409);
    } catch (const std::bad_alloc&) {
      return json_response({{"error", "out of memory"}}, 503);
    } catch (const std::exception& e) {
      return json_response({{"error", std::string("internal error: ") + workspace_.strip(e.what())}}, 500);
    }
  } catch (...) {
    ApiResponse fallback;
    fallback.status = 500;
    fallback.body = "{\"error\":\"internal error\"}";
    return fallback;
  }
}

}  // namespace lp::studio
