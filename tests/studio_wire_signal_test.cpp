// The studio fuzzer's wire check (tests/support/studio_wire.h) under signals: libFuzzer's
// -timeout arms a SIGALRM every timeout/2 + 1 s on the fuzzing thread, and poll() returns
// EINTR whatever SA_RESTART says. The check once took that for "no answer and no close within
// 5 s" on an incomplete head, whose 408 the gate sends 0.25 s after the connection.
#include <gtest/gtest.h>
#include <pthread.h>
#include <signal.h>

#include <atomic>
#include <chrono>
#include <thread>

#include "app/studio/studio.h"
#include "tests/support/studio_wire.h"
#include "tests/support/test_support.h"

namespace lp {
namespace {

extern "C" void studio_wire_test_on_signal(int) {}

// The first wire check of the process starts the server over its studio, which must outlive it.
studio::Studio& studio_wire_test_studio() {
  static test::TempDir dir;
  static studio::Studio* s = [] {
    studio::StudioOptions o;
    o.workspace = dir.path();
    o.max_running = 0;
    return new studio::Studio(o);
  }();
  return *s;
}

TEST(StudioWireSignals, ASignalWhileTheAnswerIsAwaitedIsNoTimeout) {
  struct sigaction on {
  }, old{};
  on.sa_handler = studio_wire_test_on_signal;  // as libFuzzer's: no SA_RESTART
  sigemptyset(&on.sa_mask);
  ASSERT_EQ(::sigaction(SIGUSR2, &on, &old), 0);
  // Every 5 ms on this thread, through the whole exchange (at least the gate's 0.25 s): every
  // wait of the check is interrupted, not one that a moment happens to hit.
  const pthread_t checker = ::pthread_self();
  std::atomic<bool> done{false};
  std::thread pest([&] {
    while (!done.load()) {
      ::pthread_kill(checker, SIGUSR2);
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  });
  // The fuzz input: a head whose last line ends "\r*\n", never complete, answered 408.
  const std::string verdict = test::check_studio_wire(studio_wire_test_studio(),
                                                      "GET /static/a%\xd4"
                                                      "0b HTTP/1.1\r\nHost: $HOST\r\n\r*\n");
  done = true;
  pest.join();
  ::sigaction(SIGUSR2, &old, nullptr);
  EXPECT_EQ(verdict, "");
}

}  // namespace
}  // namespace lp
