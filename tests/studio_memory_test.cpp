// Issue #29, item 9: one memory budget for the whole studio. Each request checked its own input
// against the budget, so six concurrent GET /api/guide.png of an 8192x8192 PNG took the studio to
// 3.3 GB. What a request or job will allocate is reserved from one ledger first: a request that
// would pass the budget waits for room, then gets a 503 with the reason; a job is refused at once.
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "app/studio/studio.h"
#include "support/test_support.h"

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
  ApiResponse guide() { return studio->handle(ApiRequest{"GET", "/api/guide.png", {{"path", "guides/strokes.png"}}, ""}); }
};

std::string error_of(const ApiResponse& r) { return Json::parse(r.body).value("error", ""); }

TEST(StudioMemory, ARequestThatWouldPassTheSharedBudgetGetsA503WithTheReason) {
  Budgeted b(0.0);
  EXPECT_EQ(b.guide().status, 200);
  EXPECT_EQ(b.studio->memory().in_use(), 0u);  // given back once answered
  {
    // What another request or job holds: all but 1 MiB of the 64.
    const auto held = b.studio->memory().reserve(std::uint64_t{63} << 20, "another request", std::chrono::milliseconds(0));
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

}  // namespace
}  // namespace lp
