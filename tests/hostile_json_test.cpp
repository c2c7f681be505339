// Issue #18, points 1 and 10: every JSON document goes through parse_json_text, which refuses deep
// nesting, oversized documents, repeated keys and bytes after the document before it builds the
// values. A config whose metadata held 100,000 nested arrays once crashed optimize, animate and
// sweep (SIGSEGV in nlohmann's recursive dump of the kept config).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <pthread.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <fstream>
#include <thread>

#include "framework/core/error.h"
#include "framework/core/json_reader.h"
#include "framework/core/memory_budget.h"
#include "framework/image/image.h"
#include "framework/image/image_io.h"
#include "framework/pattern/pattern_io.h"
#include "tests/support/hostile.h"
#include "tests/support/random_pattern.h"

namespace lp {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::StartsWith;

std::string nested(int depth, const std::string& inner = "") {
  return std::string(static_cast<std::size_t>(depth), '[') + inner + std::string(static_cast<std::size_t>(depth), ']');
}

std::string input_error(const std::string& text, const JsonLimits& limits = default_json_limits()) {
  return test::message_of<InputError>([&] { (void)parse_json_text(text, "x.json", limits); });
}

TEST(JsonDocument, NestingIsCappedAtSixtyFourLevelsBeforeAnyValueIsBuilt) {
  EXPECT_EQ(json_depth(parse_json_text(nested(64), "x.json")), 64);
  EXPECT_EQ(
      input_error(nested(65)), "x.json: " + [] {
        std::string p;
        for (int i = 0; i < 64; ++i) p += "/0";
        return p;
      }() + ": arrays and objects nested deeper than 64 levels (the limit, docs/limits.md)");
  // 100,000 levels: refused at level 65, in no time, never reaching a recursive dump or destructor.
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_THAT(input_error("{\"metadata\": " + nested(100000) + "}"), StartsWith("x.json: /metadata/0/0/0"));
  std::string objects;
  for (int i = 0; i < 100000; ++i) objects += "{\"a\":";
  EXPECT_THAT(input_error(objects), HasSubstr("nested deeper than 64 levels"));
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 1.0);
}

TEST(JsonDocument, DuplicateKeysAreRefusedWithTheirPointer) {
  EXPECT_EQ(input_error(R"({"seed": 1, "seed": 2})"),
            "x.json: /seed: duplicate key (a key may appear once in an object)");
  EXPECT_EQ(input_error(R"({"a": [{"k": 1}, {"k": 1, "j/~": 0, "j/~": 2}]})"),
            "x.json: /a/1/j~1~0: duplicate key (a key may appear once in an object)");
  EXPECT_NO_THROW(parse_json_text(R"({"a": {"k": 1}, "b": {"k": 1}})", "x.json"));  // same key, other objects
}

TEST(JsonDocument, BytesAfterTheDocumentAreRefusedANulByteIncluded) {
  EXPECT_EQ(input_error("{} x"),
            "x.json: malformed JSON at line 1, column 4: syntax error while parsing value - "
            "invalid literal; last read: '{} x'; expected end of input");
  EXPECT_EQ(input_error(std::string("{}\0{\"seed\": 2}", 14)),
            "x.json: malformed JSON at line 1, column 3: a NUL byte (JSON text holds none)");
  EXPECT_EQ(input_error("{}\n\n  {}"),
            "x.json: malformed JSON at line 3, column 3: syntax error while parsing value - "
            "unexpected '{'; expected end of input");
  EXPECT_NO_THROW(parse_json_text("{} \n\t\r\n", "x.json"));  // trailing whitespace is JSON
}

TEST(JsonDocument, MessagesNeverEchoRawBytes) {
  const std::string msg = input_error("\x89PNG\r\n\x1a\n");
  EXPECT_THAT(msg, HasSubstr("\\x89"));
  for (unsigned char c : msg) EXPECT_TRUE(c >= 0x20 && c < 0x7f) << "byte " << int(c) << " in: " << msg;
}

TEST(JsonDocument, SizeAndValueCapsHoldBeforeTheValuesExist) {
  JsonLimits small = default_json_limits();
  small.max_bytes = 100;
  EXPECT_THAT(input_error(std::string(101, ' '), small),
              StartsWith("x.json: is 101 bytes, more than the limit of 100 bytes"));
  // 100,000 zeros are 200 KB of text but 3.2 MB of values (32 bytes a slot, counted generously).
  JsonLimits values = default_json_limits();
  values.max_value_bytes = 1 << 20;
  std::string zeros = "[";
  for (int i = 0; i < 100000; ++i) zeros += i ? ",0" : "0";
  zeros += "]";
  EXPECT_THAT(input_error(zeros, values),
              StartsWith("x.json: holds more values than the limit for one JSON document allows"));
  values.max_value_bytes = 4 << 20;
  EXPECT_EQ(parse_json_text(zeros, "x.json", values).size(), 100000u);
  // The defaults follow the memory budget: an eighth of it for the text, half for the values.
  EXPECT_EQ(default_json_limits().max_bytes, kDefaultMemoryBudget / 8);
  EXPECT_EQ(default_json_limits().max_value_bytes, kDefaultMemoryBudget / 2);
  EXPECT_EQ(default_json_limits().max_depth, 64);
}

TEST(JsonDocument, AFileOverTheCapIsRefusedFromItsSizeAndAPipeWhileItIsRead) {
  test::TempDir dir;
  JsonLimits small = default_json_limits();
  small.max_bytes = 1000;
  test::write_text(dir / "big.json", std::string(5000, '['));  // malformed too: the size is said first
  EXPECT_EQ(test::message_of<InputError>([&] { (void)parse_json_file(dir / "big.json", small); }),
            (dir / "big.json").string() +
                ": is 5000 bytes, more than the limit of 1000 bytes for one JSON document "
                "(LIGHTPLAN_MEMORY_BUDGET, docs/limits.md)");
  // A named FIFO is refused before anything opens it (issue 29, item 6); a stream (a shell's
  // <(...), an anonymous pipe) is read, and stops at the cap.
  ASSERT_EQ(::mkfifo((dir / "fifo.json").c_str(), 0600), 0);
  EXPECT_THAT(test::message_of<InputError>([&] { (void)parse_json_file(dir / "fifo.json", small); }),
              HasSubstr("fifo.json: is a FIFO (named pipe)"));
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  std::thread writer([&] {
    // The reader stops reading once past the cap: this thread's writes then fail (EPIPE)
    // instead of raising SIGPIPE, which would end the whole test program.
    sigset_t pipe_signal;
    sigemptyset(&pipe_signal);
    sigaddset(&pipe_signal, SIGPIPE);
    pthread_sigmask(SIG_BLOCK, &pipe_signal, nullptr);
    const std::string chunk(100, ' ');
    for (int i = 0; i < 100; ++i)  // 10,000 bytes, more than the cap
      if (::write(fds[1], chunk.data(), chunk.size()) < 0) break;
    ::close(fds[1]);
  });
  const fs::path stream = "/dev/fd/" + std::to_string(fds[0]);
  EXPECT_THAT(test::message_of<InputError>([&] { (void)parse_json_file(stream, small); }),
              HasSubstr("is more than the limit of 1000 bytes for one JSON document"));
  ::close(fds[0]);
  writer.join();
}

TEST(JsonDocument, LinksThatLeadNowhereSaySo) {
  test::TempDir dir;
  fs::create_symlink(dir / "b.json", dir / "a.json");
  fs::create_symlink(dir / "a.json", dir / "b.json");
  fs::create_symlink(dir / "gone.json", dir / "dangling.json");
  EXPECT_EQ(test::message_of<InputError>([&] { (void)parse_json_file(dir / "a.json"); }),
            (dir / "a.json").string() + ": cannot be read: Too many levels of symbolic links");
  EXPECT_EQ(test::message_of<InputError>([&] { (void)parse_json_file(dir / "dangling.json"); }),
            (dir / "dangling.json").string() + ": is a symbolic link to a missing file");
  EXPECT_EQ(test::message_of<InputError>([&] { (void)parse_json_file(dir / "none.json"); }),
            (dir / "none.json").string() + ": no such file");
  EXPECT_EQ(test::message_of<InputError>([&] { (void)parse_json_file(dir.path()); }),
            dir.path().string() + ": is a folder, expected a JSON file");
}

TEST(JsonDocument, SetValuesAreJsonOrTextButNeverDeepOrRepeated) {
  EXPECT_FALSE(parse_json_if_json("hello", "--set a").has_value());
  EXPECT_FALSE(parse_json_if_json("1 2", "--set a").has_value());
  EXPECT_EQ(*parse_json_if_json("[1, 2]", "--set a"), Json::array({1, 2}));
  EXPECT_THAT(test::message_of<InputError>([] { (void)parse_json_if_json(nested(1000), "--set a"); }),
              HasSubstr("nested deeper than 64 levels"));
  EXPECT_THAT(test::message_of<InputError>([] { (void)parse_json_if_json(R"({"k": 1, "k": 2})", "--set a"); }),
              HasSubstr("/k: duplicate key"));
}

TEST(JsonDocument, ExcerptsOfHugeValuesAreShortAndQuick) {
  Json big = Json::array();
  for (int i = 0; i < 2000000; ++i) big.push_back(i);
  const auto t0 = std::chrono::steady_clock::now();
  const std::string e = json_excerpt(big);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 0.05);
  EXPECT_EQ(e.size(), 60u);
  EXPECT_THAT(e, StartsWith("[0,1,2,3,4,5,6,7,8,9,10,11,"));
  EXPECT_EQ(json_excerpt(Json(std::string(1000000, 'x'))).size(), 60u);
}

// ---- the commands ----

class HostileJsonCli : public ::testing::Test {
 protected:
  void SetUp() override {
    write_image(dir / "guide.png", Image(32, 24, 1, 0.5f));
    save_pattern(dir / "p.json", test::random_pattern(32, 24, 5, 4, 8, 1));
  }
  // Exit 2, one line naming `file`, and the folder exactly as it was: the inputs byte for byte,
  // nothing new (no run file, no temporary, no index).
  void expect_refused(const std::vector<std::string>& args, const std::string& file, const std::string& what) {
    const test::Snapshot before = test::snapshot(dir.path());
    const test::CliResult r = test::run_cli(args);
    test::expect_error(r, 2, file, what);
    EXPECT_THAT(test::changes(before, test::snapshot(dir.path())), ::testing::IsEmpty());
  }
  test::TempDir dir;
};

TEST_F(HostileJsonCli, DeeplyNestedMetadataIsRefusedByEveryCommand) {
  const std::string deep = "{\"metadata\": " + nested(100000) + "}";
  test::write_text(dir / "deep.json", deep);
  const std::string cfg = (dir / "deep.json").string(), out = (dir / "out").string();
  expect_refused({"optimize", cfg, "--guide", (dir / "guide.png").string(), "-o", out + ".h5", "--max-seconds", "1"},
                 cfg, "/metadata/0/0/0");
  expect_refused({"animate", (dir / "p.json").string(), cfg, "--frames", "1", "-o", out}, cfg, "nested deeper than 64");
  expect_refused({"export", (dir / "p.json").string(), cfg, "-o", out + ".glb"}, cfg, "nested deeper than 64");
  test::write_text(dir / "exp.json",
                   R"({"guide": "guide.png", "grid": {"seed": [1]}, "analysis": )" + nested(100000) + "}");
  expect_refused({"sweep", (dir / "exp.json").string(), "-o", (dir / "sweep").string()}, (dir / "exp.json").string(),
                 "/analysis/0/0");
  // The pattern itself, and --set: 50,000 levels (an argument may hold 128 KiB).
  test::write_text(
      dir / "deep_pattern.json", R"({"width": 8, "height": 8, "shapes": ["builtin:circle"], "instances": [],
    "metadata": )" + nested(100000) + "}");
  expect_refused({"render", (dir / "deep_pattern.json").string(), "-o", out + ".png"},
                 (dir / "deep_pattern.json").string(), "nested deeper than 64");
  test::write_text(dir / "c.json", "{}");
  const std::vector<std::string> base = {
      "optimize",  (dir / "c.json").string(), "--guide", (dir / "guide.png").string(), "-o",
      out + ".h5", "--max-seconds",           "1"};
  auto with = [&](std::vector<std::string> extra) {
    std::vector<std::string> a = base;
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  };
  expect_refused(with({"--set", "metadata=" + nested(50000)}), "--set metadata", "nested deeper than 64");
  std::string path = "metadata";
  for (int i = 0; i < 200; ++i) path += ".a";
  expect_refused(with({"--set", path + "=1"}), "--set", "nested deeper than 64");
}

TEST_F(HostileJsonCli, DuplicateKeysAndTrailingBytesAreRefused) {
  test::write_text(dir / "dup.json", R"({"seed": 1, "stop": {"max_seconds": 1}, "seed": 2})");
  test::write_text(dir / "trail.json", std::string("{\"seed\": 1}\0garbage", 19));
  for (const auto& [name, what] : {std::pair{"dup.json", "/seed: duplicate key"}, {"trail.json", "a NUL byte"}}) {
    const std::string cfg = (dir / name).string();
    expect_refused({"optimize", cfg, "--guide", (dir / "guide.png").string(), "-o", (dir / "r.h5").string()}, cfg,
                   what);
  }
  test::write_text(dir / "dup_pattern.json", R"({"width": 8, "height": 8, "width": 9, "shapes": ["builtin:circle"],
    "instances": []})");
  expect_refused({"render", (dir / "dup_pattern.json").string(), "-o", (dir / "o.png").string()},
                 (dir / "dup_pattern.json").string(), "/width: duplicate key");
}

}  // namespace
}  // namespace lp
