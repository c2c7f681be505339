// Issue #18, point 5: inputs within the old per-side caps exhausted memory or aborted: a
// 10M-instance pattern (240 MB) ended in std::bad_alloc thrown while unwinding (exit 134); a
// 16384x16384 RGBA PNG, a 16384x16384 pattern, --size 16384x12288 and a 10M-triangle GLB each
// needed more than 4 GB. Now every limit derives from the memory budget (docs/limits.md) and is
// checked on what the input declares, before the memory is taken; what still runs out of memory
// says so on one line with exit code 1.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <fstream>

#include "framework/core/error.h"
#include "framework/core/memory_budget.h"
#include "framework/image/guide.h"
#include "framework/image/image.h"
#include "framework/image/image_io.h"
#include "framework/pattern/pattern_io.h"
#include "framework/shape/gltf_loader.h"
#include "tests/support/gltf_builder.h"
#include "tests/support/hostile.h"
#include "tests/support/image_fixtures.h"
#include "tests/support/sanitizers.h"

namespace lp {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// Refused in a small process: far below what the input would have taken.
constexpr long kSmallRssKb = 400 * 1024;

class HostileLimits : public ::testing::Test {
 protected:
  void SetUp() override {
    write_image(dir / "guide.png", Image(32, 24, 1, 0.5f));
    test::write_text(dir / "c.json",
                     R"({"stop": {"max_iterations": 1, "max_seconds": 0}, "track": {"preview": false}})");
  }
  void expect_refused(const std::vector<std::string>& args, const std::string& file, const std::string& what,
                      const std::vector<std::string>& env = {}) {
    const test::Snapshot before = test::snapshot(dir.path());
    const test::CliResult r = test::run_cli_env(args, env);
    test::expect_error(r, 2, file, what);
    EXPECT_LT(r.max_rss_kb, kSmallRssKb) << "peak " << r.max_rss_kb << " KiB";
    EXPECT_THAT(test::changes(before, test::snapshot(dir.path())), ::testing::IsEmpty());
  }
  std::string d(const std::string& name) const { return (dir / name).string(); }
  test::TempDir dir;
};

TEST(MemoryBudget, ParsesSizesAndRefusesNonsense) {
  EXPECT_EQ(parse_memory_size("4G", "LIGHTPLAN_MEMORY_BUDGET"), std::uint64_t{4} << 30);
  EXPECT_EQ(parse_memory_size("1536M", "x"), std::uint64_t{1536} << 20);
  EXPECT_EQ(parse_memory_size("1.5GB", "x"), std::uint64_t{3} << 29);
  EXPECT_EQ(parse_memory_size("100000000", "x"), 100000000u);
  for (const char* bad : {"", "lots", "-1G", "4Q", "1M", "2T", "nan", "4 G"})
    EXPECT_THAT(test::message_of<InputError>([&] { (void)parse_memory_size(bad, "LIGHTPLAN_MEMORY_BUDGET"); }),
                HasSubstr("LIGHTPLAN_MEMORY_BUDGET: '" + std::string(bad) + "': expected a size like 4G"));
  EXPECT_EQ(format_bytes(kDefaultMemoryBudget), "1.5 GiB");
  EXPECT_EQ(format_bytes(std::uint64_t{96} << 20), "96 MiB");
  // The default fits in 2 GB with the program's own ~150 MB.
  EXPECT_LE(kDefaultMemoryBudget + (std::uint64_t{150} << 20), std::uint64_t{2'000'000'000});
}

TEST_F(HostileLimits, ATenMillionInstancePatternIsRefusedFromItsFileSize) {
  {
    std::ofstream f(dir / "huge.json", std::ios::binary);
    f << R"({"width":512,"height":512,"shapes":["builtin:circle"],"instances":[)";
    for (int i = 0; i < 10'000'000; ++i) f << (i ? "," : "") << R"({"x":1,"y":2,"scale":3})";
    f << "]}";
  }
  ASSERT_EQ(fs::file_size(dir / "huge.json"), 240000068u);
  expect_refused({"render", d("huge.json"), "-o", d("out.png")}, d("huge.json"),
                 ": is 240000068 bytes, more than the limit of 192 MiB for one JSON document (LIGHTPLAN_MEMORY_BUDGET");
}

TEST_F(HostileLimits, InstanceAndValueLimitsFollowTheBudget) {
  // At a 64 MiB budget: 32,768 instances, 8 MiB of JSON text, 32 MiB of parsed values.
  const std::vector<std::string> small = {"LIGHTPLAN_MEMORY_BUDGET=64M"};
  auto pattern = [&](const std::string& name, int n) {
    std::ofstream f(dir / name, std::ios::binary);
    f << R"({"width":64,"height":64,"shapes":["builtin:circle"],"instances":[)";
    for (int i = 0; i < n; ++i) f << (i ? "," : "") << R"({"x":1,"y":2,"scale":3})";
    f << "]}";
  };
  pattern("over.json", 32769);
  expect_refused({"render", d("over.json"), "-o", d("out.png")}, d("over.json"),
                 ": has 32769 instances, more than the limit of 32768 (LIGHTPLAN_MEMORY_BUDGET, docs/limits.md)",
                 small);
  pattern("at.json", 32768);
  const test::CliResult ok = test::run_cli_env({"render", d("at.json"), "-o", d("at.png")}, small);
  EXPECT_EQ(ok.exit_code, 0) << ok.err;
  fs::remove(dir / "at.png");
  // 3.5 million numbers in 7 MiB of text would take over 100 MiB as values.
  {
    std::ofstream f(dir / "values.json", std::ios::binary);
    f << R"({"width":8,"height":8,"shapes":["builtin:circle"],"instances":[],"metadata":[)";
    for (int i = 0; i < 3'500'000; ++i) f << (i ? ",0" : "0");
    f << "]}";
  }
  expect_refused({"render", d("values.json"), "-o", d("out.png")}, d("values.json"),
                 ": holds more values than the limit for one JSON document allows (they would need over 32 MiB", small);
  expect_refused({"render", d("at.json"), "-o", d("out.png")}, "LIGHTPLAN_MEMORY_BUDGET", "'lots': expected a size",
                 {"LIGHTPLAN_MEMORY_BUDGET=lots"});
}

TEST_F(HostileLimits, AHugeGuideIsRefusedFromItsHeader) {
  // A 16384x16384 RGBA PNG header over one row of pixels: the size is all the reader sees first.
  test::write_bytes(dir / "big.png", test::make_png({16384, 16384, 8, 6}, {std::string(16384 * 4, '\0')}));
  expect_refused({"optimize", d("c.json"), "--guide", d("big.png"), "--size", "64x64", "-o", d("r.h5")}, d("big.png"),
                 ": is 16384x16384 pixels with 4 channels, which need about 6.0 GiB to read as a guide, more than the "
                 "memory budget of 1.5 GiB (LIGHTPLAN_MEMORY_BUDGET, docs/limits.md)");
  // A budget that holds it lets the header pass (probing reads nothing else).
  const ImageSize s = probe_image_size(dir / "big.png", 16384, std::uint64_t{8} << 30);
  EXPECT_EQ(s.width, 16384);
  EXPECT_EQ(s.height, 16384);
}

TEST_F(HostileLimits, RenderSizesAreCheckedBeforeAnythingIsAllocated) {
  test::write_text(dir / "wide.json", R"({"width":16384,"height":16384,"shapes":["builtin:circle"],"instances":[]})");
  expect_refused(
      {"render", d("wide.json"), "-o", d("out.png")}, d("wide.json"),
      ": the pattern's size = 16384x16384: 268435456 pixels need about 8.0 GiB to render, more than the memory "
      "budget of 1.5 GiB (LIGHTPLAN_MEMORY_BUDGET, docs/limits.md)");
  expect_refused({"animate", d("wide.json"), d("c.json"), "--frames", "1", "-o", d("frames")}, d("wide.json"),
                 "268435456 pixels need about 16 GiB to render");
  expect_refused({"score", d("wide.json"), "--guide", d("guide.png"), "--aspect", "stretch"}, d("wide.json"),
                 "to render");
  expect_refused({"optimize", d("c.json"), "--guide", d("guide.png"), "--size", "16384x12288", "-o", d("r.h5")},
                 "--size = 16384x12288: 201326592 pixels need about 15 GiB to render", "");
  test::write_text(dir / "sized.json", R"({"size": [16384, 12288]})");
  expect_refused({"optimize", d("sized.json"), "--guide", d("guide.png"), "-o", d("r.h5")},
                 d("sized.json") + ": /size = ", "16384x12288");
}

TEST_F(HostileLimits, ATenMillionTriangleGlbIsRefusedBeforeItsMeshIsBuilt) {
  // 10M triangles of index 0 over three vertices: 120 MB of indices, all the file holds.
  test::GltfBuilder b;
  const int positions = b.add_positions({0, 0, 0, 1, 0, 0, 0, 1, 0});
  const std::size_t offset = b.add_bytes(std::string(120'000'000, '\0').data(), 120'000'000);
  const int view = b.add_view(offset, 120'000'000);
  b.add_node(b.add_mesh(positions, b.add_accessor(view, 0, test::gl::UNSIGNED_INT, 30'000'000, "SCALAR")));
  b.add_scene({0});
  b.write_glb(dir.path(), "huge");
  test::write_text(dir / "p.json",
                   R"({"width":64,"height":64,"shapes":["huge.glb"],"instances":[{"x":32,"y":32,"scale":20}]})");
  const test::Snapshot before = test::snapshot(dir.path());
  const test::CliResult r = test::run_cli({"render", d("p.json"), "-o", d("out.png")});
  test::expect_error(r, 2, d("p.json") + ": /shapes/0: " + d("huge.glb"),
                     "more than " + std::to_string(default_max_triangles()) + " triangles (the limit");
  EXPECT_LT(r.max_rss_kb, 2'000'000) << "peak " << r.max_rss_kb << " KiB";  // it needed over 4 GB
  EXPECT_THAT(test::changes(before, test::snapshot(dir.path())), ::testing::IsEmpty());
  EXPECT_EQ(default_max_triangles(), kDefaultMemoryBudget / kBytesPerTriangle);
}

TEST_F(HostileLimits, RunningOutOfMemoryAnywayIsOneLineAndExitCodeOne) {
  // AddressSanitizer reserves terabytes of shadow address space at start-up, which ulimit -v
  // forbids, and its allocator aborts instead of throwing bad_alloc: the Release tree tests this.
  if (test::kUnderAddressSanitizer)
    GTEST_SKIP() << "not under AddressSanitizer (ulimit -v and its shadow memory exclude each other)";
  // A budget far above what the process may take (a 3 GB address space): the 16384x16384 frame
  // passes the limit and its allocation fails.
  test::write_text(dir / "wide.json", R"({"width":16384,"height":16384,"shapes":["builtin:circle"],"instances":[]})");
  const test::CliResult r = test::run_program_env(
      "/bin/sh",
      {"-c", "ulimit -v 3000000 && exec \"$0\" \"$@\"", LIGHTPLAN_BINARY, "render", d("wide.json"), "-o", d("out.png")},
      {"LIGHTPLAN_MEMORY_BUDGET=64G"});
  test::expect_error(r, 1, "out of memory while rendering " + d("out.png"),
                     "(LIGHTPLAN_MEMORY_BUDGET, docs/limits.md)");
  EXPECT_FALSE(fs::exists(dir / "out.png"));
}

}  // namespace
}  // namespace lp
