// Assimp in a child process. Mutated files from assimp's own test models crashed assimp 5.2
// inside its FBX and PLY importers (a double free in aiScene's destructor after a failed import,
// reads out of bounds), faults no check before it can foresee, and a COLLADA mutant ran for
// minutes. So the import and the flattening run in a fork()ed child, with a memory limit (what
// the process uses plus the memory budget) and a time limit; the child sends the mesh back
// through a pipe, and a child that dies of a signal or runs out of time is one InputError
// naming the file. The parent checks what comes back (counts, every index) as if it were a file.
#include <fcntl.h>
#include <malloc.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <functional>
#include <new>
#include <stdexcept>

#if defined(__SANITIZE_ADDRESS__)
#define LP_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define LP_SANITIZED 1
#endif
#endif
#ifdef LP_SANITIZED
#include <sanitizer/common_interface_defs.h>
#endif

#include "framework/core/error.h"
#include "framework/core/memory_budget.h"
#include "framework/shape/assimp_internal.h"

namespace lp::assimp_detail {

namespace {

enum : char { kMesh = 'M', kInputError = 'E', kOutOfMemory = 'O', kFailure = 'F' };

template <class T>
void put(std::string& out, const T& v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

void put_string(std::string& out, const std::string& s) {
  put(out, static_cast<std::uint64_t>(s.size()));
  out += s;
}

std::string encode(const AssimpMesh& a) {
  std::string out(1, kMesh);
  out.reserve(32 + a.mesh.positions.size() * 24 + a.mesh.triangles.size() * 12);
  put(out, static_cast<std::uint64_t>(a.mesh.positions.size()));
  put(out, static_cast<std::uint64_t>(a.mesh.triangles.size()));
  put(out, static_cast<std::uint64_t>(a.warnings.size()));
  for (const auto& p : a.mesh.positions) out.append(reinterpret_cast<const char*>(p.data()), 3 * sizeof(double));
  for (const auto& t : a.mesh.triangles) out.append(reinterpret_cast<const char*>(t.data()), 3 * sizeof(std::uint32_t));
  for (const auto& w : a.warnings) put_string(out, w);
  return out;
}

class Reader {
 public:
  Reader(const std::string& b, const std::string& name) : b_(b), name_(name) {}
  template <class T>
  T get() {
    T v;
    take(&v, sizeof v);
    return v;
  }
  void take(void* to, std::uint64_t n) {
    if (n > b_.size() - at_) fail_input(name_, "the importer's process sent a short answer");
    std::memcpy(to, b_.data() + at_, n);
    at_ += n;
  }
  std::string string() {
    const auto n = get<std::uint64_t>();
    std::string s(n <= b_.size() - at_ ? n : 0, '\0');
    take(s.data(), n);
    return s;
  }
  std::uint64_t left() const { return b_.size() - at_; }

 private:
  const std::string& b_;
  const std::string& name_;
  std::uint64_t at_ = 0;
};

AssimpMesh decode(const std::string& b, const std::string& name) {
  Reader r(b, name);
  const char kind = r.get<char>();
  if (kind == kInputError) throw InputError(r.string());
  if (kind == kOutOfMemory) throw std::bad_alloc();
  if (kind != kMesh) fail_input(name, "the importer failed: " + printable(r.string()));
  const auto nv = r.get<std::uint64_t>(), nt = r.get<std::uint64_t>(), nw = r.get<std::uint64_t>();
  if (nv > r.left() / 24 || nt > r.left() / 12 || nw > r.left() / 8) fail_input(name, "the importer's process sent a short answer");
  AssimpMesh a;
  a.mesh.positions.resize(nv);
  for (auto& p : a.mesh.positions) r.take(p.data(), 3 * sizeof(double));
  a.mesh.triangles.resize(nt);
  for (auto& t : a.mesh.triangles) {
    r.take(t.data(), 3 * sizeof(std::uint32_t));
    for (auto i : t)
      if (i >= nv) fail_input(name, "the importer's process sent a triangle index out of range");
  }
  for (std::uint64_t i = 0; i < nw; ++i) a.warnings.push_back(r.string());
  return a;
}

// The process's data segment now (VmData), so the child's limit adds the budget to it.
std::uint64_t data_bytes() {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind("VmData:", 0) == 0) return std::stoull(line.substr(7)) * 1024;
  return 0;
}

void write_all(int fd, const std::string& s) {
  for (std::size_t at = 0; at < s.size();) {
    const ssize_t n = ::write(fd, s.data() + at, s.size() - at);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    at += static_cast<std::size_t>(n);
  }
}

[[noreturn]] void child(int fd, const std::function<AssimpMesh()>& import, std::uint64_t memory, unsigned seconds) {
  // A fault here is the child's own end, reported by the parent: not a crash report of a
  // fuzzer's handlers (libFuzzer would save it as a finding of the parent) or a core dump.
  for (int s : {SIGSEGV, SIGBUS, SIGILL, SIGFPE, SIGABRT, SIGALRM}) ::signal(s, SIG_DFL);
  // Assimp's own asserts print (Debian builds them in): the one line is the parent's to write.
  if (const int null = ::open("/dev/null", O_WRONLY); null >= 0) {
    ::dup2(null, STDOUT_FILENO);
    ::dup2(null, STDERR_FILENO);
  }
  const rlimit no_core{0, 0};
  ::setrlimit(RLIMIT_CORE, &no_core);
#ifdef LP_SANITIZED
  __sanitizer_set_death_callback(nullptr);
  (void)memory;  // a sanitizer's shadow memory is terabytes of address space: no data limit
#else
  const rlimit mem{memory, memory};
  ::setrlimit(RLIMIT_DATA, &mem);
#endif
  ::alarm(seconds);
  std::string out;
  try {
    out = encode(import());
  } catch (const InputError& e) {
    out = std::string(1, kInputError);
    put_string(out, e.what());
  } catch (const std::bad_alloc&) {
    out = std::string(1, kOutOfMemory);
  } catch (const std::exception& e) {
    out = std::string(1, kFailure);
    put_string(out, e.what());
  }
  write_all(fd, out);
  ::_exit(0);  // no destructors, no atexit: they belong to the parent
}

}  // namespace

AssimpMesh run_isolated(const std::string& name, const std::function<AssimpMesh()>& import, const AssimpLimits& limits) {
  int fds[2];
  if (::pipe(fds) != 0) throw std::runtime_error("cannot make a pipe for the importer: " + std::string(std::strerror(errno)));
  const std::uint64_t memory = data_bytes() + memory_budget();
  // Freed heap the child would reuse costs it a copy-on-write fault per page: hand it back first.
  ::malloc_trim(0);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw std::runtime_error("cannot start the importer's process: " + std::string(std::strerror(errno)));
  }
  if (pid == 0) {
    ::close(fds[0]);
    child(fds[1], import, memory, limits.max_seconds);
  }
  ::close(fds[1]);
  std::string answer;
  answer.reserve(1 << 20);
  char buf[1 << 16];
  for (;;) {
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    answer.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    if (sig == SIGALRM) fail_input(name, "took more than " + std::to_string(limits.max_seconds) + " s to read (the importer was stopped)");
    const char* abbrev = sigabbrev_np(sig);
    fail_input(name, "the importer crashed reading it (signal " + std::to_string(sig) + ", SIG" + (abbrev ? abbrev : "?") +
                         "): the file is malformed");
  }
  if (answer.empty()) fail_input(name, "the importer ended without an answer (exit status " + std::to_string(WEXITSTATUS(status)) + ")");
  return decode(answer, name);
}

}  // namespace lp::assimp_detail
