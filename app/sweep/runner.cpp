#include "app/sweep/runner.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <deque>
#include <map>
#include <stdexcept>
#include <thread>

#include "framework/core/error.h"
#include "framework/core/output_file.h"
#include "app/sweep/sweep_index.h"

extern char** environ;

namespace lp {

namespace fs = std::filesystem;

namespace {

std::atomic<int> g_signal{0};

extern "C" void on_sweep_signal(int sig) { g_signal.store(sig); }

// No SA_RESTART: a blocking waitpid returns EINTR so the loop sees the signal at once.
void install_signals() {
  g_signal.store(0);
  struct sigaction sa {};
  sa.sa_handler = on_sweep_signal;
  sigemptyset(&sa.sa_mask);
  for (int sig : {SIGINT, SIGTERM}) sigaction(sig, &sa, nullptr);
}

void restore_signals() {
  for (int sig : {SIGINT, SIGTERM}) std::signal(sig, SIG_DFL);
}

// The fd number a child sees its run's lock at; it only has to outlive exec.
constexpr int kChildLockFd = 100;

struct Lock {
  int fd = -1;
  bool try_take(const fs::path& path) {
    fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) throw std::runtime_error(path.string() + ": cannot open the lock file: " + std::strerror(errno));
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return true;
    release();
    return false;
  }
  void take(const fs::path& path) {
    fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) throw std::runtime_error(path.string() + ": cannot open the lock file: " + std::strerror(errno));
    while (::flock(fd, LOCK_EX) != 0 && errno == EINTR) {
      if (g_signal.load()) break;
    }
  }
  void release() {
    if (fd >= 0) ::close(fd);
    fd = -1;
  }
};

struct Job {
  const PlannedRun* run = nullptr;  // nullptr: the animate source
  std::string id;
  pid_t pid = -1;
  Lock lock;
  std::chrono::steady_clock::time_point start;
};

pid_t spawn(const std::vector<std::string>& argv, const fs::path& log, int lock_fd) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&fa, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, 1, 2);
  // The lock fd is close-on-exec in the sweep; a dup2 to another number gives the child a copy
  // without that flag, so the lock lives as long as the child does.
  if (lock_fd >= 0)
    posix_spawn_file_actions_adddup2(&fa, lock_fd, lock_fd == kChildLockFd ? kChildLockFd + 1 : kChildLockFd);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, args[0], &fa, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw std::runtime_error(std::string("cannot start ") + args[0] + ": " + std::strerror(rc));
  return pid;
}

fs::path source_run(const fs::path& dir) { return dir / "source.h5"; }
fs::path source_pattern(const fs::path& dir) { return dir / "source.pattern.json"; }

std::vector<std::string> source_command(const fs::path& dir) {
  return {self_executable().string(),
          "optimize",
          (dir / "source.config.json").string(),
          "-o",
          source_run(dir).string(),
          "--quiet",
          "--force"};
}

bool is_finished(const Experiment& e, const PlannedRun* run, const fs::path& dir) {
  if (!run) return read_run_file(source_run(dir), 0).finished() && fs::exists(source_pattern(dir));
  const fs::path out = dir / run_output(e, *run);
  return (e.kind == ExperimentKind::Optimize ? read_run_file(out, 0) : read_animation_file(out)).finished();
}

// Removes what a killed or failed attempt left, then writes the run's config.
void prepare(const Experiment& e, const PlannedRun* run, const fs::path& dir) {
  std::error_code ec;
  if (!run) {
    for (const char* name : {"source.h5", "source.pattern.json", "source.png", "source.preview.png"})
      fs::remove(dir / name, ec);
    Json cfg = e.source_config;
    if (!cfg.contains("threads")) cfg["threads"] = 0;
    write_file_atomic(dir / "source.config.json", cfg.dump(2) + "\n");
    return;
  }
  const fs::path runs = dir / "runs";
  if (e.kind == ExperimentKind::Optimize) {
    for (const char* ext : {".h5", ".pattern.json", ".png", ".preview.png"}) fs::remove(runs / (run->id + ext), ec);
  } else {
    fs::remove(runs / run->id / "animation.h5", ec);
  }
  write_file_atomic(runs / (run->id + ".config.json"), run->config.dump(2) + "\n");
}

// One line of the sweep's report, formatted into memory; the attribute has the compiler check the format.
__attribute__((format(printf, 1, 2))) std::string sweep_line(const char* format, ...) {
  std::va_list args, again;
  va_start(args, format);
  va_copy(again, args);
  const int n = std::vsnprintf(nullptr, 0, format, args);
  va_end(args);
  std::string line(static_cast<std::size_t>(std::max(n, 0)) + 1, '\0');
  std::vsnprintf(line.data(), line.size(), format, again);
  va_end(again);
  line.resize(line.size() - 1);
  return line;
}

std::string describe(int status) {
  if (WIFEXITED(status)) return "exit " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return std::string("killed by ") + strsignal(WTERMSIG(status));
  return "ended";
}

}  // namespace

fs::path self_executable() {
  std::error_code ec;
  fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find the lightplan binary (/proc/self/exe)");
  return p;
}

std::vector<std::string> run_command(const Experiment& e, const PlannedRun& run, const fs::path& dir) {
  const fs::path runs = dir / "runs";
  const std::string exe = self_executable().string();
  if (e.kind == ExperimentKind::Optimize)
    return {
        exe,       "optimize", (runs / (run.id + ".config.json")).string(), "-o", (runs / (run.id + ".h5")).string(),
        "--quiet", "--force"};
  return {exe,
          "animate",
          source_pattern(dir).string(),
          (runs / (run.id + ".config.json")).string(),
          "--frames",
          std::to_string(e.frames),
          "-o",
          (runs / run.id).string(),
          "--guide",
          e.guide.string(),
          "--force"};
}

namespace {

// One sweep's queue of runs and the children running them: select, start, collect, report.
class SweepLoop {
 public:
  SweepLoop(const Experiment& e, const Plan& plan, const SweepOptions& o)
      : e_(e), plan_(plan), o_(o), runs_dir_(o.dir / "runs") {}

  int run() {
    std::error_code ec;
    fs::create_directories(runs_dir_, ec);
    if (ec) fail_output(runs_dir_.string(), "cannot create the folder: " + ec.message());
    install_signals();
    queue_selected_runs();
    while (!queue_.empty() || !active_.empty()) {
      if (g_signal.load()) {
        for (auto& [pid, job] : active_) ::kill(pid, SIGTERM);
        queue_.clear();
      }
      const bool started = start_what_can_run();
      if (active_.empty()) {
        if (!queue_.empty() && !started) std::this_thread::sleep_for(std::chrono::milliseconds(200));
        continue;
      }
      collect_one();
    }
    return finish();
  }

 private:
  void queue_selected_runs() {
    std::size_t selected = 0, skipped_done = 0;
    for (const auto& run : plan_.runs) {
      if (!o_.only.empty() ? run.id != o_.only : static_cast<int>(run.position % o_.shards) != o_.shard - 1) continue;
      ++selected;
      if (is_finished(e_, &run, o_.dir)) {
        ++skipped_done;
        continue;
      }
      queue_.push_back(Job{&run, run.id, -1, {}, {}});
    }
    o_.progress(sweep_line("sweep %s: %zu runs selected, %zu already done, %zu to run, %d at a time -> %s",
                           e_.name.c_str(), selected, skipped_done, queue_.size(), o_.jobs, o_.dir.c_str()));
    total_ = queue_.size();
    // Every animation reads the source's pattern: optimize it first, alone and on every core.
    if (e_.kind == ExperimentKind::Animate && !queue_.empty() && !is_finished(e_, nullptr, o_.dir))
      queue_.push_front(Job{nullptr, "source", -1, {}, {}});
    source_pending_ = !queue_.empty() && queue_.front().run == nullptr;
  }

  // Starts queued runs up to the job count; a run locked by another sweep goes to the back.
  bool start_what_can_run() {
    bool started = false;
    std::size_t tries = queue_.size();
    while (!g_signal.load() && static_cast<int>(active_.size()) < o_.jobs && tries-- > 0 && !queue_.empty()) {
      Job job = std::move(queue_.front());
      queue_.pop_front();
      if (source_pending_ && job.run != nullptr) {  // animations wait for their source
        queue_.push_back(std::move(job));
        continue;
      }
      const fs::path lock_path = job.run ? runs_dir_ / (job.id + ".lock") : o_.dir / "source.lock";
      if (!job.lock.try_take(lock_path)) {  // someone else is running it: look again later
        queue_.push_back(std::move(job));
        continue;
      }
      if (is_finished(e_, job.run, o_.dir)) {  // it finished while we waited for its lock
        job.lock.release();
        if (!job.run) source_pending_ = false;
        else ++done_;
        continue;
      }
      prepare(e_, job.run, o_.dir);
      const auto argv = job.run ? run_command(e_, *job.run, o_.dir) : source_command(o_.dir);
      const fs::path log = job.run ? runs_dir_ / (job.id + ".log") : o_.dir / "source.log";
      job.start = std::chrono::steady_clock::now();
      job.pid = spawn(argv, log, job.lock.fd);
      started = true;
      active_.emplace(job.pid, std::move(job));
    }
    return started;
  }

  // Waits for one child and records how its run ended.
  void collect_one() {
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, 0);
    if (pid < 0) return;  // EINTR: a signal; the loop top handles it
    auto it = active_.find(pid);
    if (it == active_.end()) return;
    Job job = std::move(it->second);
    active_.erase(it);
    job.lock.release();
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - job.start).count();
    const bool ok = is_finished(e_, job.run, o_.dir);
    if (!job.run) {
      source_pending_ = false;
      if (!ok) {  // nothing can be animated without it
        o_.problem(sweep_line("lightplan: sweep: the source optimize run failed (%s); see %s", describe(status).c_str(),
                              (o_.dir / "source.log").c_str()));
        queue_.clear();
        ++failed_;
      }
      return;
    }
    ok ? ++done_ : ++failed_;
    const auto rows = rebuild_index(o_.dir, e_, plan_);
    const RunFileInfo& info = rows[job.run->position].info;
    if (ok)
      o_.progress(sweep_line("[%d/%zu] %s done in %.1f s: z %.5f", done_ + failed_, total_, job.id.c_str(), secs,
                             info.z_final));
    else
      o_.progress(sweep_line("[%d/%zu] %s %s (%s); log: %s", done_ + failed_, total_, job.id.c_str(),
                             info.status.c_str(), describe(status).c_str(), (runs_dir_ / (job.id + ".log")).c_str()));
  }

  int finish() {
    rebuild_index(o_.dir, e_, plan_);
    const int sig = g_signal.load();
    restore_signals();
    o_.progress(sweep_line("index: %s", (o_.dir / "index.h5").c_str()));
    if (sig) {
      o_.problem(sweep_line("lightplan: sweep stopped by %s; rerun the same command to finish it", strsignal(sig)));
      return 130;
    }
    if (failed_ > 0) {
      o_.problem(sweep_line("lightplan: error: %d of %zu runs failed (their logs are beside them in %s)", failed_,
                            total_, runs_dir_.c_str()));
      return 1;
    }
    return 0;
  }

  const Experiment& e_;
  const Plan& plan_;
  const SweepOptions& o_;
  const fs::path runs_dir_;
  std::deque<Job> queue_;
  std::map<pid_t, Job> active_;
  std::size_t total_ = 0;
  int failed_ = 0, done_ = 0;
  bool source_pending_ = false;
};

}  // namespace

int run_sweep(const Experiment& e, const Plan& plan, const SweepOptions& o) {
  if (!o.progress || !o.problem)
    throw std::logic_error("run_sweep: SweepOptions needs both its progress and problem sinks");
  return SweepLoop(e, plan, o).run();
}

}  // namespace lp
