#include "tests/support/studio_wire.h"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <memory>
#include <thread>

#include "app/studio/server.h"
#include "app/studio/studio.h"

namespace lp::test {

namespace {

using Clock = std::chrono::steady_clock;

int wire_server_port(studio::Studio& studio) {
  static int port = [&studio] {
    std::signal(SIGPIPE, SIG_IGN);  // as cmd_studio does
    studio::ServerOptions o;
    o.port = 0;
    o.threads = 4;
    o.gate.head_deadline_s = 0.25;
    o.stream.read = std::chrono::milliseconds(250);  // a short body is cut as soon as a head is
    o.stream.all_reads = std::chrono::milliseconds(1000);
    static studio::Server server(studio, o);  // lives as long as the process: its thread serves
    const int p = server.bind();
    static std::thread serving([] { server.run(); });
    // Stopped and joined at exit, before the statics above are destroyed: a server destroyed while
    // its own run() still serves is a use after free (the CI's studio fuzz finding, at libFuzzer's
    // exit after -max_total_time). Registered after both were made, so it runs before either dies.
    std::atexit([] {
      server.stop();
      if (serving.joinable()) serving.join();
    });
    return p;
  }();
  return port;
}

// Sends `bytes` with a pause at each marker; false if the server cut the connection first.
bool wire_send(int s, const std::string& bytes) {
  int pauses = 0;
  for (std::size_t at = 0; at < bytes.size();) {
    const std::size_t mark = bytes.find("\xff\xff", at);
    const std::size_t end = mark == std::string::npos ? bytes.size() : mark;
    for (std::size_t sent = at; sent < end;) {
      const ssize_t n = ::send(s, bytes.data() + sent, end - sent, MSG_NOSIGNAL);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) return false;
      sent += static_cast<std::size_t>(n);
    }
    if (mark == std::string::npos) break;
    if (++pauses <= 16) std::this_thread::sleep_for(std::chrono::milliseconds(20));
    at = mark + 2;
  }
  return true;
}

std::string wire_verdict(const std::string& answer) {
  if (answer.empty()) return "";
  if (answer.rfind("HTTP/1.1 ", 0) != 0 || answer.size() < 12)
    return "not an HTTP/1.1 answer: " + answer.substr(0, 200);
  const int status = std::atoi(answer.c_str() + 9);
  if (status < 200 || status >= 500) return "answered " + std::to_string(status) + ": " + answer.substr(0, 400);
  const std::size_t body = answer.find("\r\n\r\n");
  if (status >= 400 && (body == std::string::npos || answer.find("{\"error\":", body) != body + 4))
    return "a " + std::to_string(status) + " without a JSON error: " + answer.substr(0, 400);
  return "";
}

// A connect that a signal interrupted goes on in the background: its outcome is the socket's
// error once it is writable.
bool wire_connect(int s, const sockaddr_in& a) {
  if (::connect(s, reinterpret_cast<const sockaddr*>(&a), sizeof a) == 0) return true;
  if (errno != EINTR) return false;
  for (pollfd p{s, POLLOUT, 0};;) {
    const int n = ::poll(&p, 1, 5000);
    if (n < 0 && errno == EINTR) continue;
    int error = 0;
    socklen_t len = sizeof error;
    return n > 0 && ::getsockopt(s, SOL_SOCKET, SO_ERROR, &error, &len) == 0 && error == 0;
  }
}

constexpr const char* kWireTimeout = "no answer and no close within 5 s";

// Every call here may be interrupted by a signal: libFuzzer's -timeout is a SIGALRM every
// timeout/2 + 1 s, delivered to this thread, and poll() returns EINTR whatever SA_RESTART says.
// Taken for a timeout, that was the studio fuzzer's one stall (an incomplete head whose 408
// comes 0.25 s after the connection; the same input replayed alone was answered).
std::string wire_exchange(studio::Studio& studio, const std::string& bytes) {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(wire_server_port(studio)));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (!wire_connect(s, a)) {
    ::close(s);
    return "cannot connect to the studio";
  }
  // Not half-closed after: httplib takes a peer that shut its side for one that left, and answers
  // nothing. The server's short timeouts end what the bytes leave unfinished.
  std::string wire = bytes;
  const std::string host = "127.0.0.1:" + std::to_string(ntohs(a.sin_port));
  for (std::size_t at; (at = wire.find("$HOST")) != std::string::npos;) wire.replace(at, 5, host);
  wire_send(s, wire);
  std::string answer;
  const auto until = Clock::now() + std::chrono::seconds(5);
  for (char buf[4096];;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - Clock::now()).count();
    pollfd p{s, POLLIN, 0};
    const int ready = left <= 0 ? 0 : ::poll(&p, 1, static_cast<int>(left));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) {
      ::close(s);
      return kWireTimeout;
    }
    const ssize_t n = ::recv(s, buf, sizeof buf, 0);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // closed (a reset after the answer counts as closed)
    answer.append(buf, static_cast<std::size_t>(n));
  }
  ::close(s);
  return wire_verdict(answer);
}

}  // namespace

std::string check_studio_wire(studio::Studio& studio, const std::string& bytes) { return wire_exchange(studio, bytes); }

}  // namespace lp::test
