// GatedSocketStream's waits under a signal storm: every wait is interrupted (EINTR) long before
// its timeout. A wait that started its whole timeout again after each signal never ended while
// the signals went on, so a client that was silent (or a peer that never took its bytes) held
// a worker for as long as anything kept signalling the process. The storm here goes on until
// the call returns or for 10 s, 50 times the timeout: the call must end while it still blows,
// an order of events rather than a measured time, whatever the machine's load.
#include <gtest/gtest.h>
#include <pthread.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "app/studio/socket_stream.h"

namespace lp {
namespace {

using namespace std::chrono_literals;

extern "C" void socket_stream_test_on_signal(int) {}

struct StreamTestSocketPair {
  int fds[2] = {-1, -1};
  StreamTestSocketPair() { EXPECT_EQ(::socketpair(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK, 0, fds), 0); }
  ~StreamTestSocketPair() {
    for (int fd : fds)
      if (fd >= 0) ::close(fd);
  }
};

// Runs `call` on this thread while another signals it every 2 ms; true if `call` returned
// before the storm gave up (10 s).
bool returns_during_a_signal_storm(const std::function<void()>& call) {
  struct sigaction on {
  }, old{};
  on.sa_handler = socket_stream_test_on_signal;  // no SA_RESTART: poll() returns EINTR
  sigemptyset(&on.sa_mask);
  EXPECT_EQ(::sigaction(SIGUSR2, &on, &old), 0);
  const pthread_t caller = ::pthread_self();
  std::atomic<bool> returned{false}, gave_up{false};
  std::thread pest([&] {
    const auto end = std::chrono::steady_clock::now() + 10s;
    while (!returned.load()) {
      if (std::chrono::steady_clock::now() > end) {
        gave_up = true;
        return;
      }
      ::pthread_kill(caller, SIGUSR2);
      std::this_thread::sleep_for(2ms);
    }
  });
  call();
  const bool during = !gave_up.load();
  returned = true;
  pest.join();
  ::sigaction(SIGUSR2, &old, nullptr);
  return during;
}

studio::StreamTimeouts stream_test_timeouts() {
  studio::StreamTimeouts t;
  t.read = 200ms;
  t.write = 200ms;
  t.all_reads = 60s;
  return t;
}

TEST(StudioSocketStream, ASilentClientsReadTimesOutThroughASignalStorm) {
  StreamTestSocketPair s, stop;
  studio::GatedSocketStream stream(s.fds[0], "", stop.fds[0], stream_test_timeouts());
  char buf[16];
  ssize_t got = 0;
  EXPECT_TRUE(returns_during_a_signal_storm([&] { got = stream.read(buf, sizeof buf); }));
  EXPECT_EQ(got, -1);  // a timeout, not bytes
}

TEST(StudioSocketStream, AWriteToAPeerThatTakesNothingTimesOutThroughASignalStorm) {
  StreamTestSocketPair s, stop;
  studio::GatedSocketStream stream(s.fds[0], "", stop.fds[0], stream_test_timeouts());
  const std::vector<char> block(1 << 16, 'x');
  while (::send(s.fds[0], block.data(), block.size(), MSG_DONTWAIT) > 0) {
  }  // the socket's buffers full: no room until the peer reads, which it never does
  ssize_t sent = 0;
  EXPECT_TRUE(returns_during_a_signal_storm([&] { sent = stream.write(block.data(), block.size()); }));
  EXPECT_EQ(sent, -1);
}

TEST(StudioSocketStream, TheGatesBytesThenTheSocketsAreReadThroughASignalStorm) {
  StreamTestSocketPair s, stop;
  studio::GatedSocketStream stream(s.fds[0], "GET", stop.fds[0], stream_test_timeouts());
  char buf[16];
  ASSERT_EQ(stream.read(buf, sizeof buf), 3);  // the gate's bytes first
  ASSERT_EQ(::send(s.fds[1], "ab", 2, 0), 2);
  ssize_t got = 0;
  EXPECT_TRUE(returns_during_a_signal_storm([&] { got = stream.read(buf, sizeof buf); }));
  EXPECT_EQ(std::string(buf, static_cast<std::size_t>(std::max<ssize_t>(got, 0))), "ab");
}

// A reader that takes all the socket holds every 20 ms, so each of the writer's waits for room is
// far shorter than the write timeout: only an overall budget for the answer's waits ends it.
// Whether it does is an order of events: the writes must fail (or succeed) before the reader
// has drained 500 times, at least 10 s, whatever the load.
struct StreamTestDrain {
  bool writes_ended_first = false;
  ssize_t last = 0;
  std::size_t written = 0;
};

StreamTestDrain write_to_a_draining_reader(studio::GatedSocketStream& stream, int reader_fd, std::size_t bytes) {
  StreamTestDrain d;
  std::atomic<bool> done{false}, gave_up{false};
  std::thread reader([&] {
    std::vector<char> sink(1 << 16);
    for (int drains = 0; !done.load(); ++drains) {
      if (drains == 500) {
        gave_up = true;
        ::shutdown(reader_fd, SHUT_RDWR);  // ends the writes, and so the test, either way
        return;
      }
      std::this_thread::sleep_for(20ms);
      while (::recv(reader_fd, sink.data(), sink.size(), MSG_DONTWAIT) > 0) {
      }
    }
  });
  const std::vector<char> block(1 << 16, 'x');
  while (d.written < bytes) {
    d.last = stream.write(block.data(), std::min(block.size(), bytes - d.written));
    if (d.last <= 0) break;
    d.written += static_cast<std::size_t>(d.last);
  }
  d.writes_ended_first = !gave_up.load();
  done = true;
  reader.join();
  return d;
}

TEST(StudioSocketStream, AnAnswerToAReaderThatKeepsTakingLittleEndsAtTheWriteBudget) {
  StreamTestSocketPair s, stop;
  studio::StreamTimeouts t = stream_test_timeouts();
  t.all_writes = 300ms;
  t.write_bytes_per_s = std::size_t{1} << 40;  // its bytes earn no more waiting
  studio::GatedSocketStream stream(s.fds[0], "", stop.fds[0], t);
  const StreamTestDrain d = write_to_a_draining_reader(stream, s.fds[1], std::size_t{1} << 40);
  EXPECT_TRUE(d.writes_ended_first);
  EXPECT_EQ(d.last, -1);
}

TEST(StudioSocketStream, AReaderThatKeepsTakingGetsALargeAnswerOnWhatItsBytesEarn) {
  StreamTestSocketPair s, stop;
  studio::StreamTimeouts t = stream_test_timeouts();
  t.write = 5s;
  t.all_writes = 100ms;         // spent in five drains without what the bytes earn
  t.write_bytes_per_s = 10000;  // a drain of the socket's buffers earns seconds more
  studio::GatedSocketStream stream(s.fds[0], "", stop.fds[0], t);
  const std::size_t bytes = std::size_t{4} << 20;
  const StreamTestDrain d = write_to_a_draining_reader(stream, s.fds[1], bytes);
  EXPECT_TRUE(d.writes_ended_first);
  EXPECT_EQ(d.written, bytes);
}

}  // namespace
}  // namespace lp
