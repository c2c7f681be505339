#include "framework/core/temporaries.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>

namespace lp {

namespace {

// Lock-free slots: a handler may read them while any thread fills or clears one. (A handler that
// runs while another thread frees a temporary's name may unlink a stale string; it names no file
// of ours then, and unlink() fails harmlessly.)
constexpr int kSlots = 256;
std::atomic<const char*> g_temporaries[kSlots];
static_assert(std::atomic<const char*>::is_always_lock_free, "the signal handler needs lock-free slots");
constexpr int kChildSlots = 16;
std::atomic<int> g_children[kChildSlots];  // 0: free
static_assert(std::atomic<int>::is_always_lock_free, "the signal handler needs lock-free slots");

extern "C" void on_terminating_signal(int sig) { die_of_signal(sig); }

}  // namespace

int remember_temporary(const char* path) {
  for (int i = 0; i < kSlots; ++i) {
    const char* none = nullptr;
    if (g_temporaries[i].compare_exchange_strong(none, path)) return i;
  }
  return -1;
}

void forget_temporary(int slot) {
  if (slot >= 0 && slot < kSlots) g_temporaries[slot].store(nullptr);
}

int remember_child(int pid) {
  for (int i = 0; i < kChildSlots; ++i) {
    int none = 0;
    if (g_children[i].compare_exchange_strong(none, pid)) return i;
  }
  return -1;
}

void forget_child(int slot) {
  if (slot >= 0 && slot < kChildSlots) g_children[slot].store(0);
}

void remove_temporaries() {
  // Reaped before the unlink, so a child cannot create or reopen a temporary after it is removed.
  for (auto& c : g_children)
    if (const int pid = c.exchange(0); pid > 0) {
      ::kill(pid, SIGKILL);
      ::waitpid(pid, nullptr, 0);
    }
  for (auto& t : g_temporaries)
    if (const char* path = t.load()) ::unlink(path);
}

void die_of_signal(int sig) {
  remove_temporaries();
  struct sigaction sa {};
  sa.sa_handler = SIG_DFL;
  sigemptyset(&sa.sa_mask);
  sigaction(sig, &sa, nullptr);
  // The signal is blocked while its handler runs: unblocked, raise() ends the process now.
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, sig);
  pthread_sigmask(SIG_UNBLOCK, &set, nullptr);
  ::raise(sig);
  ::_exit(128 + sig);  // not reached: every one of these signals terminates by default
}

void clean_temporaries_on_signals() {
  struct sigaction sa {};
  sa.sa_handler = on_terminating_signal;
  sigemptyset(&sa.sa_mask);
  for (int sig : {SIGINT, SIGTERM, SIGHUP}) {
    // An ignored signal stays ignored: nohup ignores SIGHUP, a shell's background job SIGINT.
    struct sigaction old {};
    if (sigaction(sig, nullptr, &old) == 0 && old.sa_handler == SIG_IGN) continue;
    sigaction(sig, &sa, nullptr);
  }
}

}  // namespace lp
