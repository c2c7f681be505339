#include "framework/optimize/stop.h"

#include <csignal>

#include "framework/core/temporaries.h"

namespace lp {

namespace {
std::atomic<bool> g_stop{false};
static_assert(std::atomic<bool>::is_always_lock_free, "the signal handler needs a lock-free flag");

// The first signal asks the command to stop; a second ends it at once, temporaries removed.
extern "C" void on_stop_signal(int sig) {
  if (g_stop.exchange(true, std::memory_order_relaxed)) die_of_signal(sig);
}
}  // namespace

std::atomic<bool>& stop_flag() { return g_stop; }

void install_stop_signals() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

}  // namespace lp
