// The option tables written by hand stay true to the code: each strategy's header comment lists
// exactly its section's keys (nested objects' keys indented under them) with the same defaults,
// and docs/options.md holds what `lightplan options --markdown` prints.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <regex>
#include <sstream>

#include "app/cli/option_sections.h"
#include "strategies/registry.h"
#include "tests/support/test_support.h"

namespace lp {
namespace {

std::string read_text(const std::string& rel) { return test::read_text(test::source_dir() / rel); }

struct Row {
  int indent;
  std::string key, value;
};

// Rows "//   key   default   text" of the comment that opens `text` (3 spaces: the section's
// keys; 5: the keys of the object named on the row above).
std::vector<Row> table_rows(const std::string& text) {
  // A value: a number, a string, true or false, {}, or a parenthesised note for "absent".
  static const std::regex row(R"re(^//( {3}| {5})([a-z_0-9]+) +(-?[0-9][^ ]*|"[^"]*"|true|false|\{\}|\([^)]*\))(?: .*)?$)re");
  std::vector<Row> rows;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line) && line.rfind("//", 0) == 0;) {
    std::smatch m;
    if (std::regex_match(line, m, row)) rows.push_back({static_cast<int>(m[1].length()), m[2], m[3]});
  }
  return rows;
}

const SectionSpec& section(const std::vector<SectionSpec>& all, const std::string& id) {
  for (const auto& s : all)
    if (s.id == id) return s;
  throw std::runtime_error("no section " + id);
}

// The comment's default against the listing's: the same number or JSON value, "{}" for an
// object, "(...)" for a key whose absence means something no value says.
void expect_same_default(const std::string& where, const Row& row, const OptionSpec& o) {
  if (o.default_value.is_null()) {
    EXPECT_EQ(row.value.front(), '(') << where;
    return;
  }
  if (o.type == OptionType::Object) {
    EXPECT_EQ(row.value, "{}") << where;
    return;
  }
  Json written;
  ASSERT_NO_THROW(written = Json::parse(row.value)) << where << ": " << row.value;
  if (written.is_number() && o.default_value.is_number())
    EXPECT_EQ(written.get<double>(), o.default_value.get<double>()) << where;
  else
    EXPECT_EQ(written, o.default_value) << where;
}

TEST(OptionDocs, EachStrategysHeaderListsItsKeysWithTheirDefaults) {
  const std::vector<SectionSpec> all = strategy_option_sections();
  for (const std::string& name : strategy_names()) {
    const std::string file = "strategies/" + name + "/" + name + ".cpp";
    const std::vector<Row> rows = table_rows(read_text(file));
    const SectionSpec& s = section(all, "strategy/" + name);
    std::vector<std::string> listed, written;
    const OptionSpec* object = nullptr;
    std::size_t nested = 0;
    for (const Row& r : rows) {
      if (r.indent == 3) {
        if (object) {
          EXPECT_EQ(nested, section(all, object->section).options.size()) << file << ": " << object->key;
        }
        object = nullptr;
        written.push_back(r.key);
        const auto it = std::find_if(s.options.begin(), s.options.end(), [&](const OptionSpec& o) { return o.key == r.key; });
        if (it == s.options.end()) {
          ADD_FAILURE() << file << ": the comment lists " << r.key << ", which the code does not take";
          continue;
        }
        expect_same_default(file + ": " + r.key, r, *it);
        if (it->type == OptionType::Object) object = &*it, nested = 0;
        continue;
      }
      ASSERT_NE(object, nullptr) << file << ": " << r.key << " is indented under no object";
      const SectionSpec& inner = section(all, object->section);
      const auto it = std::find_if(inner.options.begin(), inner.options.end(), [&](const OptionSpec& o) { return o.key == r.key; });
      ASSERT_NE(it, inner.options.end()) << file << ": " << object->key << "/" << r.key << " is not in the code";
      ++nested;
      expect_same_default(file + ": " + object->key + "/" + r.key, r, *it);
    }
    if (object) {
      EXPECT_EQ(nested, section(all, object->section).options.size()) << file << ": " << object->key;
    }
    for (const OptionSpec& o : s.options) listed.push_back(o.key);
    std::sort(listed.begin(), listed.end());
    std::sort(written.begin(), written.end());
    EXPECT_EQ(written, listed) << file;
  }
}

TEST(OptionDocs, TheTableReaderSeesRowsAndSkipsProse) {
  const auto rows = table_rows("// intro\n//\n//   alpha   12   help text\n//                continued\n"
                               "//     inner  \"x\"  nested\n//   beta    (estimated)\n// prose again\n"
                               "//     evaluates in parallel\n#include \"x.h\"\n//   gamma 1 after the comment\n");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].key, "alpha");
  EXPECT_EQ(rows[0].value, "12");
  EXPECT_EQ(rows[1].indent, 5);
  EXPECT_EQ(rows[1].value, "\"x\"");
  EXPECT_EQ(rows[2].value, "(estimated)");
}

// docs/options.md: a hand-written head, then exactly the generated tables after the marker.
TEST(OptionDocs, TheOptionsPageHoldsTheGeneratedTables) {
  const std::string page = read_text("docs/options.md");
  const std::string marker = "<!-- generated by `lightplan options --markdown`; do not edit below -->\n";
  const auto at = page.find(marker);
  ASSERT_NE(at, std::string::npos);
  EXPECT_EQ(page.substr(at + marker.size()), cli::options_markdown(cli::option_sections()))
      << "regenerate: (sed '/^<!-- generated/q' docs/options.md; lightplan options --markdown) > new.md";
}

}  // namespace
}  // namespace lp
