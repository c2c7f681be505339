// The program's side of the importer's process (assimp_helper.h). lightplan-import is started
// with posix_spawn (glibc's is a vfork: no copy of this process's page tables, no copy-on-write
// faults; a fork()ed child of the program cost 2.8-4x the GLB load, benchmarks/RESULTS.md), the
// request and the answer in memory files (memfd) it finds at descriptors 3 and 4. Once it has
// exited the answer is read back and checked (assimp_protocol.cpp); a death by a signal or a
// limit is one InputError naming the file.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/mman.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "framework/core/error.h"
#include "framework/core/memory_budget.h"
#include "framework/shape/assimp_internal.h"
#include "framework/shape/assimp_protocol.h"

#if defined(__SANITIZE_ADDRESS__)
#define LP_ISOLATE_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define LP_ISOLATE_SANITIZED 1
#endif
#endif

extern char** environ;

namespace lp::assimp_detail {

namespace {

[[noreturn]] void fail_import_system(const std::string& what) {
  throw std::runtime_error(what + ": " + std::strerror(errno));
}

// A memory file, closed with its owner. Kept above the descriptors the helper is given, so that
// handing them over (dup2 to 3 and 4) never overwrites one with the other.
struct ImportMemoryFile {
  int fd = -1;
  explicit ImportMemoryFile(const char* name) {
    const int raw = ::memfd_create(name, MFD_CLOEXEC);
    if (raw < 0) fail_import_system("cannot make a memory file for the importer");
    fd = ::fcntl(raw, F_DUPFD_CLOEXEC, kAnswerFd + 1);
    ::close(raw);
    if (fd < 0) fail_import_system("cannot make a memory file for the importer");
  }
  ~ImportMemoryFile() { ::close(fd); }
  ImportMemoryFile(const ImportMemoryFile&) = delete;
  ImportMemoryFile& operator=(const ImportMemoryFile&) = delete;
};

// This process's environment with what the helper needs added: malloc tuned for a short life.
// A fresh process faults in every page it touches, and on a virtual machine a 4 KiB page fault
// costs 10-20 us, a 2 MiB one little more: the 100,000-triangle FBX took 12,000 faults and 181 ms
// of CPU in the helper as glibc's malloc comes, 875 faults and 60 ms with huge pages (hugetlb=1),
// every block under 32 MiB from the heap those go to (mmap_threshold: glibc maps blocks over
// 128 KiB apart, in 4 KiB pages) and nothing handed back before the end (trim_threshold).
constexpr const char* kHelperMallocTunables =
    "glibc.malloc.hugetlb=1:glibc.malloc.mmap_threshold=33554432:glibc.malloc.trim_threshold=1073741824";

std::vector<std::string> helper_environment() {
  std::vector<std::string> env;
  std::string tunables = std::string("GLIBC_TUNABLES=") + kHelperMallocTunables;
#ifdef LP_ISOLATE_SANITIZED
  // No data limit under a sanitizer (assimp_helper.cpp): its own RSS limit instead. The helper
  // ends by _exit (no leak check) and its reports go to /dev/null: without the leak checker and
  // the allocation stacks it starts in 430 ms of CPU instead of 570 (ASan's start, 19,000-27,000
  // page faults, is most of a sanitized helper's cost: the fuzz target runs 1-2 inputs a second).
  std::string asan = "ASAN_OPTIONS=detect_leaks=0:malloc_context_size=0:hard_rss_limit_mb=" +
                     std::to_string((memory_budget() >> 20) + 512);
#endif
  for (char** e = environ; e != nullptr && *e != nullptr; ++e) {
    const std::string v = *e;
    if (v.rfind("GLIBC_TUNABLES=", 0) == 0) tunables = v + ":" + kHelperMallocTunables;  // the later setting counts
#ifdef LP_ISOLATE_SANITIZED
    else if (v.rfind("ASAN_OPTIONS=", 0) == 0) asan = v + ":" + asan.substr(13);
#endif
    else env.push_back(v);
  }
  env.push_back(tunables);
#ifdef LP_ISOLATE_SANITIZED
  env.push_back(asan);
#endif
  return env;
}

// The spawn's file actions and attributes, released however the spawn ends.
struct HelperSpawn {
  posix_spawn_file_actions_t files;
  posix_spawnattr_t attr;
  HelperSpawn() {
    posix_spawn_file_actions_init(&files);
    posix_spawnattr_init(&attr);
  }
  ~HelperSpawn() {
    posix_spawn_file_actions_destroy(&files);
    posix_spawnattr_destroy(&attr);
  }
  HelperSpawn(const HelperSpawn&) = delete;
  HelperSpawn& operator=(const HelperSpawn&) = delete;
};

pid_t spawn_helper(const std::string& helper, int request, int answer) {
  HelperSpawn s;
  // Assimp's own asserts print (Debian builds them in): the one line is the program's to write.
  posix_spawn_file_actions_addopen(&s.files, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&s.files, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_addopen(&s.files, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&s.files, request, kRequestFd);
  posix_spawn_file_actions_adddup2(&s.files, answer, kAnswerFd);
  posix_spawn_file_actions_addclosefrom_np(&s.files, kAnswerFd + 1);  // a studio's sockets, a run file
  // Signals this process blocks or ignores (a worker thread's mask) would stay so in the helper:
  // its time limits (SIGALRM, SIGXCPU) and faults must end it. SIGINT, SIGTERM and SIGHUP keep
  // this process's disposition: ignored under nohup or in a background job, else they end both.
  sigset_t none, defaults;
  sigemptyset(&none);
  sigemptyset(&defaults);
  for (int sig : {SIGALRM, SIGXCPU, SIGSEGV, SIGBUS, SIGILL, SIGFPE, SIGABRT}) sigaddset(&defaults, sig);
  posix_spawnattr_setsigmask(&s.attr, &none);
  posix_spawnattr_setsigdefault(&s.attr, &defaults);
  posix_spawnattr_setflags(&s.attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  std::vector<std::string> env = helper_environment();
  std::vector<char*> envp;
  for (auto& v : env) envp.push_back(v.data());
  envp.push_back(nullptr);
  char* argv[] = {const_cast<char*>(helper.c_str()), const_cast<char*>(kHelperArgument), nullptr};
  pid_t pid = 0;
  if (const int rc = ::posix_spawn(&pid, helper.c_str(), &s.files, &s.attr, argv, envp.data()); rc != 0)
    throw std::runtime_error("cannot start the importer " + helper + ": " + std::strerror(rc));
  return pid;
}

int wait_for_helper(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) fail_import_system("cannot wait for the importer's process");
  return status;
}

[[noreturn]] void fail_signal(const std::string& name, int sig, const AssimpLimits& limits) {
  if (sig == SIGALRM || sig == SIGXCPU)
    fail_input(name, "took more than " + std::to_string(limits.max_seconds) + " s to read (the importer was stopped)");
  if (sig == SIGINT || sig == SIGTERM || sig == SIGHUP)
    fail_input(name, std::string("reading it was interrupted (signal ") + std::to_string(sig) + ", SIG" +
                         sigabbrev_np(sig) + ")");
  if (sig == SIGKILL)
    fail_input(name, "the importer was killed reading it (signal 9, SIGKILL: the system may be out of memory)");
  const char* abbrev = sigabbrev_np(sig);
  fail_input(name, "the importer crashed reading it (signal " + std::to_string(sig) + ", SIG" +
                       (abbrev ? abbrev : "?") + "): the file is malformed");
}

}  // namespace

AssimpMesh run_isolated(std::string_view bytes, const std::string& name, const std::filesystem::path& base_dir,
                        const AssimpLimits& limits) {
  const std::string helper = import_helper_path();
  ImportRequest r;
  r.name = name;
  r.base_dir = base_dir.string();
  r.limits = limits;
  r.memory_budget = memory_budget();
  r.parent = ::getpid();
  const ImportMemoryFile request("lightplan-import-request"), answer("lightplan-import-answer");
  write_request(request.fd, r, bytes);
  const int status = wait_for_helper(spawn_helper(helper, request.fd, answer.fd));
  if (WIFSIGNALED(status)) fail_signal(name, WTERMSIG(status), limits);
  if (::lseek(answer.fd, 0, SEEK_END) <= 0)
    fail_input(name, "the importer ended without an answer (exit status " + std::to_string(WEXITSTATUS(status)) + ")");
  return read_answer(answer.fd, name, limits);
}

}  // namespace lp::assimp_detail
