// Issue #29, item 9: one memory budget for the whole studio. Each request checked its own input
// against the budget, so six concurrent GET /api/guide.png of an 8192x8192 PNG took the studio to
// 3.3 GB. What a request or job will allocate is reserved from one ledger first: a request that
// would pass the budget waits for room, then gets a 503 with the reason; a job is refused at once.
#include <gtest/gtest.h>

#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <fstream>
#include <thread>
#include <vector>

#include "app/studio/server.h"
#include "app/studio/studio.h"
#include "framework/image/image_io.h"
#include "support/sanitizers.h"
#include "support/test_support.h"
// last: see http.h
#include "app/studio/http.h"

namespace lp {
namespace {

namespace fs = std::filesystem;
using studio::ApiRequest;
using studio::ApiResponse;

struct Budgeted {
  test::TempDir dir;
  fs::path ws = dir / "ws";
  std::unique_ptr<studio::Studio> studio;
  explicit Budgeted(double wait_s) {
    fs::create_directories(ws / "guides");
    fs::copy_file(test::source_dir() / "experiments/assets/strokes.png", ws / "guides/strokes.png");
    studio::StudioOptions o;
    o.workspace = ws;
    o.memory_budget = std::uint64_t{64} << 20;
    o.memory_wait_s = wait_s;
    studio = std::make_unique<studio::Studio>(o);
  }
  ApiResponse guide() {
    return studio->handle(ApiRequest{"GET", "/api/guide.png", {{"path", "guides/strokes.png"}}, ""});
  }
};

std::string error_of(const ApiResponse& r) { return Json::parse(r.body).value("error", ""); }

TEST(StudioMemory, ARequestThatWouldPassTheSharedBudgetGetsA503WithTheReason) {
  Budgeted b(0.0);
  EXPECT_EQ(b.guide().status, 200);
  EXPECT_EQ(b.studio->memory().in_use(), 0u);  // given back once answered
  {
    // What another request or job holds: all but 1 MiB of the 64.
    const auto held =
        b.studio->memory().reserve(std::uint64_t{63} << 20, "another request", std::chrono::milliseconds(0));
    const ApiResponse r = b.guide();
    EXPECT_EQ(r.status, 503);
    EXPECT_EQ(error_of(r).rfind("guides/strokes.png (512x384) needs about ", 0), 0u) << error_of(r);
    EXPECT_NE(error_of(r).find("63 MiB of the studio's 64 MiB"), std::string::npos) << error_of(r);
    const Json config = {{"guide", "guides/strokes.png"}, {"size", {2048, 1536}}, {"stop", {{"max_iterations", 1}}}};
    const ApiResponse job = b.studio->handle(
        ApiRequest{"POST", "/api/optimize", {}, Json{{"config", config}, {"output", "runs/big.h5"}}.dump()});
    EXPECT_EQ(job.status, 503) << job.body;
    EXPECT_FALSE(fs::exists(b.ws / "runs/big.h5"));
  }
  EXPECT_EQ(b.guide().status, 200);
}

TEST(StudioMemory, ARequestWaitsForMemoryOthersGiveBack) {
  Budgeted b(30.0);
  auto held = b.studio->memory().reserve(std::uint64_t{63} << 20, "another request", std::chrono::milliseconds(0));
  std::thread answer([&] { EXPECT_EQ(b.guide().status, 200); });
  // The request is waiting once it no longer answers at once; then the holder finishes.
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  held.release();
  answer.join();
  EXPECT_EQ(b.studio->memory().in_use(), 0u);
}

// Uploads and the pattern image reserve too (item 9's rest): before, neither did.
TEST(StudioMemory, UploadsAndPatternImagesReserveAndSayWhy) {
  Budgeted b(0.0);
  fs::create_directories(b.ws / "runs");
  fs::copy_file(test::source_dir() / "tests/data/runs/flat_schema2.h5", b.ws / "runs/flat.h5");
  const std::string png = test::read_text(test::source_dir() / "experiments/assets/strokes.png");
  auto upload = [&](const std::string& rel) {
    return b.studio->handle(ApiRequest{"POST", "/api/upload", {{"path", rel}}, png});
  };
  auto pattern = [&](const std::string& snapshot) {
    ApiRequest r{"GET", "/api/runs/pattern.png", {{"path", "runs/flat.h5"}}, ""};
    if (!snapshot.empty()) r.params.emplace("snapshot", snapshot);
    return b.studio->handle(r);
  };
  {
    const auto held =
        b.studio->memory().reserve((std::uint64_t{64} << 20) - 1024, "another request", std::chrono::milliseconds(0));
    const ApiResponse up = upload("guides/new.png");
    EXPECT_EQ(up.status, 503) << up.body;
    EXPECT_EQ(error_of(up).rfind("the upload guides/new.png needs about 4.5 MiB of memory", 0), 0u) << error_of(up);
    EXPECT_FALSE(fs::exists(b.ws / "guides/new.png"));
    const ApiResponse p = pattern("");
    EXPECT_EQ(p.status, 503) << p.body;
    EXPECT_EQ(error_of(p).rfind("runs/flat.h5's pattern (48x36) needs about", 0), 0u) << error_of(p);
    const ApiResponse s = pattern("0");
    EXPECT_EQ(s.status, 503) << s.body;
    EXPECT_EQ(error_of(s).rfind("runs/flat.h5's snapshot 0 (16x12) needs about", 0), 0u) << error_of(s);
  }
  EXPECT_EQ(upload("guides/new.png").status, 201);
  EXPECT_EQ(pattern("").status, 200);
  EXPECT_EQ(pattern("0").status, 200);
  EXPECT_EQ(b.studio->memory().in_use(), 0u);
}

std::uint64_t rss_field_bytes(const char* field) {
  std::ifstream in("/proc/self/status");
  for (std::string line; std::getline(in, line);)
    if (line.rfind(field, 0) == 0) return std::stoull(line.substr(std::string(field).size())) * 1024;
  return 0;
}

TEST(StudioMemory, ConcurrentUploadsStayWithinTheBudget) {
  // Ten uploads of a guide whose reading is reserved as 40 MiB (it takes 15), at once, under a 64 MiB budget:
  // before, all ten decoded together (the process grew 119 MiB); now each waits its turn or gets
  // a 503 saying why, and the process grows by less than the budget.
  LIGHTPLAN_SCALE_TEST_NOT_UNDER_SANITIZERS(
      "the resident size: AddressSanitizer's quarantine keeps freed memory resident");
  Budgeted b(0.0);
  const std::string png = encode_png(Image(1400, 1250, 1, 0.5f));
  { std::ofstream("/proc/self/clear_refs") << "5"; }  // the peak resident size starts again from now
  const std::uint64_t before = rss_field_bytes("VmRSS:");
  std::vector<ApiResponse> answers(10);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < answers.size(); ++i)
    threads.emplace_back([&, i] {
      answers[i] =
          b.studio->handle(ApiRequest{"POST", "/api/upload", {{"path", "guides/g" + std::to_string(i) + ".png"}}, png});
    });
  for (auto& t : threads) t.join();
  const std::uint64_t peak = rss_field_bytes("VmHWM:");
  for (const ApiResponse& a : answers) {
    EXPECT_TRUE(a.status == 201 || a.status == 503) << a.body;
    if (a.status == 503) {
      EXPECT_NE(error_of(a).find("needs about 40 MiB of memory"), std::string::npos) << error_of(a);
    }
  }
  EXPECT_GE(std::count_if(answers.begin(), answers.end(), [](const ApiResponse& a) { return a.status == 201; }), 1);
  EXPECT_LT(peak - std::min(peak, before), std::uint64_t{64} << 20) << "the studio grew past its memory budget";
}

// A large body is reserved before the server reads it (httplib holds it, the API a copy).
TEST(StudioMemory, ALargeBodyIsReservedBeforeItIsRead) {
  std::signal(SIGPIPE, SIG_IGN);
  Budgeted b(0.0);
  studio::ServerOptions so;
  so.port = 0;
  so.threads = 4;
  studio::Server server(*b.studio, so);
  const int port = server.bind();
  std::thread serving([&] { server.run(); });
  const auto held =
      b.studio->memory().reserve(std::uint64_t{60} << 20, "another request", std::chrono::milliseconds(0));
  // The head alone: the answer comes before a byte of the body is sent.
  const std::string head = "POST /api/upload?path=guides/big.json HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) +
                           "\r\nContent-Type: application/json\r\nContent-Length: 3145728\r\n\r\n";
  const int s = test::loopback_connection(port, 10);
  ASSERT_GE(s, 0);
  ASSERT_EQ(::send(s, head.data(), head.size(), MSG_NOSIGNAL), static_cast<ssize_t>(head.size()));
  const std::string answer = test::read_until_closed(s);
  ::close(s);
  EXPECT_EQ(answer.rfind("HTTP/1.1 503", 0), 0u) << answer;
  EXPECT_NE(answer.find("a request body of 3145728 bytes needs about 6.0 MiB of memory"), std::string::npos) << answer;
  server.stop();
  serving.join();
}

}  // namespace
}  // namespace lp
