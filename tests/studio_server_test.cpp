// The studio's HTTP server on loopback (app/studio/server.h): foreign Host and Origin refused,
// oversized and truncated requests answered with a JSON 4xx, URL-encoded escapes decoded before
// the workspace refuses them, event streams sent and released when the client leaves.
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <netinet/in.h>
#include <arpa/inet.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <thread>
#include <vector>

#include "app/studio/server.h"
#include "app/studio/studio.h"
#include "framework/core/error.h"
#include "support/test_support.h"
// last: see http.h
#include "app/studio/http.h"

namespace lp {
namespace {

namespace fs = std::filesystem;

struct Running {
  test::TempDir dir;
  std::unique_ptr<studio::Studio> studio;
  std::unique_ptr<studio::Server> server;
  std::thread thread;
  int port = 0;

  explicit Running(studio::HeadGateOptions gate = {}) {
    std::signal(SIGPIPE, SIG_IGN);  // as cmd_studio does
    fs::create_directories(dir / "ws/guides");
    fs::create_directories(dir / "outside");
    test::write_text(dir / "outside/secret.txt", "secret");
    fs::copy_file(test::source_dir() / "experiments/assets/strokes.png", dir / "ws/guides/strokes.png");
    studio::StudioOptions o;
    o.workspace = dir / "ws";
    o.max_body = 4096;
    o.max_upload = 1 << 20;
    studio = std::make_unique<studio::Studio>(o);
    studio::ServerOptions so;
    so.port = 0;
    so.threads = 8;
    so.gate = gate;
    server = std::make_unique<studio::Server>(*studio, so);
    port = server->bind();
    thread = std::thread([this] { server->run(); });
  }
  ~Running() {
    server->stop();
    thread.join();
  }
  httplib::Client client() const {
    httplib::Client c("127.0.0.1", port);
    c.set_read_timeout(10, 0);
    return c;
  }
  // A raw request, for what a client library would not send; returns the whole answer.
  std::string raw(const std::string& request, bool half_close = false) const {
    const int s = test::loopback_connection(port);
    EXPECT_GE(s, 0);
    EXPECT_EQ(::send(s, request.data(), request.size(), MSG_NOSIGNAL), static_cast<ssize_t>(request.size()));
    if (half_close) ::shutdown(s, SHUT_WR);
    const std::string out = test::read_until_closed(s);
    ::close(s);
    return out;
  }
  std::string host() const { return "127.0.0.1:" + std::to_string(port); }
};

int status_of(const std::string& answer) { return answer.size() > 12 ? std::atoi(answer.c_str() + 9) : -1; }

TEST(StudioServer, ForeignHostAndOriginAreRefused) {
  Running r;
  auto c = r.client();
  auto ok = c.Get("/api/info");
  ASSERT_TRUE(ok);
  EXPECT_EQ(ok->status, 200);
  EXPECT_EQ(c.Get("/api/info", {{"Origin", "http://" + r.host()}})->status, 200);
  // DNS rebinding: the attacker's name resolved to 127.0.0.1, so Host is theirs.
  auto rebound = c.Get("/api/info", {{"Host", "evil.example:" + std::to_string(r.port)}});
  EXPECT_EQ(rebound->status, 403);
  EXPECT_NE(rebound->body.find("\"error\""), std::string::npos);
  auto cross = c.Post("/api/config/save", {{"Origin", "http://evil.example"}}, "{\"path\":\"a.json\",\"config\":{}}",
                      "application/json");
  EXPECT_EQ(cross->status, 403);
  EXPECT_FALSE(fs::exists(r.dir / "ws/a.json"));
  EXPECT_EQ(status_of(r.raw("GET /api/info HTTP/1.0\r\n\r\n")), 400);  // no Host at all
}

TEST(StudioServer, MalformedRequestsGetJson4xx) {
  Running r;
  auto c = r.client();
  auto escape = c.Get("/api/file?path=%2e%2e/outside/secret.txt");
  EXPECT_EQ(escape->status, 403);
  EXPECT_EQ(escape->body.find("secret\""), std::string::npos);
  EXPECT_EQ(c.Get("/api/file?path=%2e%2e%2foutside%2fsecret.txt")->status, 403);
  auto big = c.Post("/api/config/check", std::string(5000, ' '), "application/json");
  EXPECT_EQ(big->status, 413);
  EXPECT_NE(big->body.find("\"error\""), std::string::npos);
  auto huge = c.Post("/api/upload?path=a.png", std::string((1 << 20) + 10, 'x'), "application/octet-stream");
  EXPECT_EQ(huge->status, 413);
  EXPECT_EQ(c.Get("/nothing")->status, 404);
  EXPECT_EQ(c.Delete("/api/info")->status / 100, 4);
  // A body shorter than its Content-Length from a client that stays: the read times out (5 s)
  // with a 400, and nothing is written.
  const std::string cut = r.raw("POST /api/upload?path=cut.png HTTP/1.1\r\nHost: " + r.host() +
                                "\r\nConnection: close\r\nContent-Length: 100000\r\n\r\n\x89PNG\r\n");
  EXPECT_EQ(status_of(cut) / 100, 4) << cut;
  EXPECT_FALSE(fs::exists(r.dir / "ws/cut.png"));
  const std::string garbage = r.raw("\x01\x02 nonsense\r\n\r\n");
  EXPECT_EQ(status_of(garbage) / 100, 4) << garbage;
  EXPECT_EQ(c.Get("/")->status, 200);
  EXPECT_EQ(c.Get("/static/studio.js")->status, 200);
  EXPECT_EQ(c.Get("/static/../CMakeLists.txt")->status / 100, 4);
}

TEST(StudioServer, EventStreamsAreSentAndReleased) {
  Running r;
  const Json config = {{"guide", "guides/strokes.png"},
                       {"size", {96, 72}},
                       {"threads", 1},
                       {"stop", {{"max_seconds", 0}, {"max_iterations", 0}}},
                       {"track", {{"preview", false}}}};
  auto c = r.client();
  auto started = c.Post("/api/optimize", Json{{"config", config}, {"output", "runs/a.h5"}}.dump(), "application/json");
  ASSERT_EQ(started->status, 201) << started->body;
  const std::string id = Json::parse(started->body)["id"];
  // Clients that leave mid-stream, abruptly.
  for (int k = 0; k < 5; ++k) {
    std::thread([&] {
      const int s = ::socket(AF_INET, SOCK_STREAM, 0);
      sockaddr_in a{};
      a.sin_family = AF_INET;
      a.sin_port = htons(static_cast<std::uint16_t>(r.port));
      a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
      ASSERT_EQ(::connect(s, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
      const std::string req = "GET /api/jobs/" + id + "/events HTTP/1.1\r\nHost: " + r.host() + "\r\n\r\n";
      ::send(s, req.data(), req.size(), MSG_NOSIGNAL);
      char buf[512];
      EXPECT_GT(::recv(s, buf, sizeof buf, 0), 0);
      ::close(s);
    }).join();
  }
  int events = 0;
  auto stream = r.client();
  stream.Get(("/api/jobs/" + id + "/events").c_str(), [&](const char* data, std::size_t n) {
    const std::string chunk(data, n);
    for (std::size_t at = 0; (at = chunk.find("event: state", at)) != std::string::npos; ++at) ++events;
    return events < 5;
  });
  EXPECT_GE(events, 5);
  c.Post(("/api/jobs/" + id + "/stop").c_str(), "", "application/json");
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (r.server->open_streams() > 0 && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(r.server->open_streams(), 0);
  EXPECT_EQ(c.Get("/api/jobs/999/events")->status, 404);
}

TEST(StudioServer, APortWhereAStudioListensIsRefused) {
  // Issue #29, item 2: httplib's default SO_REUSEPORT let a second studio bind the same port;
  // both listened and the kernel split the requests between the two workspaces.
  Running r;
  studio::StudioOptions o;
  o.workspace = r.dir / "ws";
  studio::Studio other(o);
  studio::ServerOptions so;
  so.port = r.port;
  studio::Server second(other, so);
  EXPECT_THROW(second.bind(), InputError);
  EXPECT_EQ(r.client().Get("/api/server")->status, 200);  // the first one still answers
}

TEST(StudioServer, NoAnswerIsFollowedByAnIdleWait) {
  // Issue #29, item 20: httplib reads a pipelined second request into the first one's buffer
  // and drops it with that buffer, then waited 5 s on the idle connection; a garbage request
  // line's 400 waited the same. Each answer now closes its connection ("Connection: close"), so
  // a client knows at once what was not answered and sends it again.
  Running r;
  for (const std::string& request : {"GET /api/info HTTP/1.1\r\nHost: " + r.host() +
                                         "\r\n\r\nGET /api/server HTTP/1.1\r\nHost: " + r.host() + "\r\n\r\n",
                                     std::string("GARBAGE\r\n\r\n")}) {
    const auto t0 = std::chrono::steady_clock::now();
    const std::string answer = r.raw(request);
    const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::size_t answers = 0;
    for (std::size_t at = answer.find("HTTP/1.1 "); at != std::string::npos; at = answer.find("HTTP/1.1 ", at + 1))
      ++answers;
    ASSERT_GE(answers, 1u) << answer;
    if (answers == 1) {
      EXPECT_NE(answer.find("Connection: close\r\n"), std::string::npos) << answer;
    }
    EXPECT_LT(took, 4.0) << "the connection idled before closing";  // it waited 5.0 s
  }
}

// Issue #29, item 8: a connection waits for its request head without a worker, within a deadline.
TEST(StudioServer, AHeadNotCompleteInTimeIsClosedWith408) {
  studio::HeadGateOptions gate;
  gate.head_deadline_s = 0.3;
  Running r(gate);
  const auto t0 = std::chrono::steady_clock::now();
  const std::string answer = r.raw("GET /api/ru");
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(status_of(answer), 408) << answer;
  EXPECT_NE(answer.find("request head not complete within 0.3 s"), std::string::npos) << answer;
  EXPECT_GE(took, 0.25);
  EXPECT_LT(took, 3.0);
  EXPECT_EQ(status_of(r.raw("GET /api/server HTTP/1.1\r\nHost: " + r.host() + "\r\n\r\n")), 200);
}

TEST(StudioServer, TheOldestWaitingConnectionOfAnAddressIsClosedFirst) {
  studio::HeadGateOptions gate;
  gate.per_address = 2;
  Running r(gate);
  std::vector<int> waiting;
  for (int i = 0; i < 2; ++i) {
    const int s = test::loopback_connection(r.port, 10);
    ASSERT_GE(s, 0);
    ASSERT_EQ(::send(s, "GET /a", 6, MSG_NOSIGNAL), 6);
    waiting.push_back(s);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));  // accepted in this order
  }
  // A third connection from 127.0.0.1, sending its whole request at once, is answered; the first
  // waiting one is closed with a 503 saying why; the second still waits.
  EXPECT_EQ(status_of(r.raw("GET /api/server HTTP/1.1\r\nHost: " + r.host() + "\r\n\r\n")), 200);
  const std::string first = test::read_until_closed(waiting[0]);
  char buf[16];
  EXPECT_EQ(status_of(first), 503) << first;
  EXPECT_NE(first.find("too many connections from 127.0.0.1"), std::string::npos) << first;
  const int flags = MSG_DONTWAIT;
  EXPECT_EQ(::recv(waiting[1], buf, sizeof buf, flags), -1);  // nothing yet: it is still waiting
  for (const int s : waiting) ::close(s);
}

}  // namespace
}  // namespace lp
