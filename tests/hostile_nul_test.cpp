// Issue #29, item 18: a NUL in a JSON string became a path cut at the NUL: the studio took
// "guides/strokes.png\u0000x" for guides/strokes.png, and "\u0000/x" failed with an empty message.
// No field takes a NUL; the reader refuses it naming the field, for the CLI and the studio alike.
#include <gtest/gtest.h>

#include "app/studio/studio.h"
#include "framework/core/error.h"
#include "framework/core/json_document.h"
#include "tests/support/test_support.h"

namespace lp {
namespace {

namespace fs = std::filesystem;

TEST(HostileNul, AStringWithANulIsRefusedNamingItsField) {
  const std::string doc = R"({"guide": {"path": "plan.png\u0000x"}, "shapes": ["builtin:circle", "a\u0000"]})";
  const std::string m = test::message_of<InputError>([&] { parse_json_text(doc, "c.json"); });
  EXPECT_EQ(m, "c.json: /guide/path: a string with a NUL character (\\u0000); no field takes one");
  EXPECT_EQ(test::message_of<InputError>([&] { parse_json_text(R"(["ok", "a\u0000"])", "c.json"); }),
            "c.json: /1: a string with a NUL character (\\u0000); no field takes one");
  EXPECT_EQ(test::message_of<InputError>([&] { parse_json_text(R"({"k\u0000": 1})", "c.json"); }),
            "c.json: a key with a NUL character (\\u0000); no field takes one");
}

TEST(HostileNul, TheStudioRefusesAGuideWithANul) {
  test::TempDir dir;
  fs::create_directories(dir / "ws/guides");
  fs::copy_file(test::source_dir() / "experiments/assets/strokes.png", dir / "ws/guides/strokes.png");
  studio::StudioOptions o;
  o.workspace = dir / "ws";
  studio::Studio s(o);
  for (const std::string guide : {R"("guides/strokes.png\u0000x")", R"("\u0000/x")"}) {
    SCOPED_TRACE(guide);
    const std::string body = R"({"config": {"guide": )" + guide + "}}";
    const studio::ApiResponse r = s.handle(studio::ApiRequest{"POST", "/api/config/check", {}, body});
    EXPECT_EQ(r.status, 400) << r.body;
    EXPECT_NE(r.body.find("/config/guide: a string with a NUL character"), std::string::npos) << r.body;
  }
}

}  // namespace
}  // namespace lp
