// Issue #29, item 4: SIGTERM ends `lightplan studio` within a second. A client trickling a request
// line one byte a second held an HTTP worker in its read, and the server waited for every worker:
// "stopping" was printed, and the process lived as long as the client kept sending.
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <regex>
#include <thread>

#include "tests/support/test_support.h"

namespace lp {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// The port the studio printed in its log ("lightplan studio: http://127.0.0.1:PORT/ ..."), 0 if
// it printed none within 30 s.
int port_in_log(const fs::path& log) {
  const std::regex url(R"(http://127\.0\.0\.1:([0-9]+)/)");
  for (const auto until = Clock::now() + std::chrono::seconds(30); Clock::now() < until;) {
    std::smatch m;
    const std::string text = test::read_text(log);
    if (std::regex_search(text, m, url)) return std::stoi(m[1]);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return 0;
}

int connect_to(int port) {
  const int s = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  EXPECT_EQ(::connect(s, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
  return s;
}

// Waits up to `seconds` for `pid` to end, sending `trickle` a byte every 200 ms meanwhile; true if
// it ended.
bool ends_within(pid_t pid, int trickle, double seconds, int& status) {
  for (const auto until = Clock::now() + std::chrono::duration<double>(seconds); Clock::now() < until;) {
    if (::waitpid(pid, &status, WNOHANG) == pid) return true;
    ::send(trickle, "G", 1, MSG_NOSIGNAL);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  return false;
}

TEST(StudioSignal, SigtermEndsTheServerWhileAClientTricklesARequest) {
  test::TempDir dir;
  fs::create_directories(dir / "ws");
  const pid_t pid = test::spawn_cli({"studio", "--workspace", (dir / "ws").string(), "--port", "0"}, dir / "log.txt");
  ASSERT_GT(pid, 0);
  const int port = port_in_log(dir / "log.txt");
  ASSERT_GT(port, 0) << test::read_text(dir / "log.txt");
  const int slow = connect_to(port);
  ::send(slow, "GET /api/in", 11, MSG_NOSIGNAL);
  // The worker is inside the request once an ordinary request on a second connection is answered.
  const int probe = connect_to(port);
  const std::string request =
      "GET /api/server HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) + "\r\nConnection: close\r\n\r\n";
  ::send(probe, request.data(), request.size(), MSG_NOSIGNAL);
  char buf[512];
  EXPECT_GT(::recv(probe, buf, sizeof buf, 0), 0);
  ::close(probe);

  ::kill(pid, SIGTERM);
  int status = 0;
  // Within a second on an idle machine; the bound allows for a loaded one, and the defect held
  // the process for as long as the client sent (here, 10 s).
  const bool ended = ends_within(pid, slow, 10.0, status);
  ::close(slow);
  if (!ended) {
    ::kill(pid, SIGKILL);
    ::waitpid(pid, &status, 0);
  }
  ASSERT_TRUE(ended) << "the studio lived on after SIGTERM: " << test::read_text(dir / "log.txt");
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << test::read_text(dir / "log.txt");
  EXPECT_NE(test::read_text(dir / "log.txt").find("stopping"), std::string::npos);
}

}  // namespace
}  // namespace lp
