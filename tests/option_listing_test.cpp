// The listing of every option (app/cli/option_sections.h, `lightplan options`) against the
// readers themselves: each section's defaults, put back where the section lives in a config,
// are accepted; an unknown key there is refused, and the refusal's list of the keys the reader
// knows is the section's own list; every choice of every choice option is accepted.
#include <gtest/gtest.h>

#include <algorithm>
#include <set>

#include "app/jobs/option_sections.h"
#include "framework/animate/animation_options.h"
#include "framework/animate/frame_options.h"
#include "framework/core/config_sections.h"
#include "framework/core/error.h"
#include "framework/export/export_options.h"
#include "framework/optimize/config.h"
#include "framework/post/blur.h"
#include "strategies/registry.h"
#include "tests/support/test_support.h"

namespace lp {
namespace {

// Every reader of a config, as optimize, animate and export run them.
void read_config(const Json& doc) {
  const RunConfig c = read_run_config(doc, "c.json", "/tmp");
  make_pipeline(c.strategy, "c.json", "/strategy");
  parse_animation_options(doc.contains("animation") ? &doc["animation"] : nullptr, "c.json", 1);
  parse_frame_options(doc.contains("frames") ? &doc["frames"] : nullptr, "c.json");
  if (doc.contains("blur")) parse_blur_options(doc["blur"], "c.json", "/blur", "/tmp");
  parse_export_options(doc.contains("export") ? &doc["export"] : nullptr, "c.json");
}

// Keys a section needs besides its defaults to be read at all (with `key` given): a blur needs
// a kernel, of the kind that takes `key`.
Json needed(const SectionSpec& s, const std::string& key = "") {
  if (s.id != "blur") return Json::object();
  if (key == "distance" || key == "pixel_size") return {{"distance", 10}, {"pixel_size", 1}};
  if (key == "radius_px") return {{"filter_image", "k.png"}, {"border", "clamp"}};
  return {{"distance_px", 10}};
}

// The section's defaults as a block (absent-by-default keys left out), plus what it needs.
Json defaults_block(const SectionSpec& s, const std::string& key = "") {
  Json b = needed(s, key);
  if (b.contains("filter_image")) return b;  // a filter image excludes the disk's keys
  for (const OptionSpec& o : s.options)
    if (!o.default_value.is_null()) b[o.key] = o.default_value;
  for (auto it = s.select.begin(); it != s.select.end(); ++it) b[it.key()] = it.value();
  return b;
}

// A config holding `block` at the section's pointer (its parents' selectors included).
Json config_with(const SectionSpec& s, const Json& block) {
  Json doc = Json::object();
  if (s.pointer.empty()) return block;
  Json::json_pointer at(s.pointer);
  doc[at] = block;
  // A nested section's parent is selected by its own keys: /strategy/schedule is annealing's.
  const std::string parent_id = s.id.substr(0, s.id.rfind('/'));
  for (const SectionSpec& p : option_sections())
    if (p.id == parent_id && p.pointer == at.parent_pointer().to_string())
      for (auto it = p.select.begin(); it != p.select.end(); ++it) doc[at.parent_pointer()][it.key()] = it.value();
  return doc;
}

std::string refusal(const Json& doc) {
  try {
    read_config(doc);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// "... unknown key (expected one of: a, b, c)" -> {a, b, c}.
std::set<std::string> known_keys(const std::string& message) {
  const std::string head = "(expected one of: ";
  const auto at = message.find(head);
  std::set<std::string> keys;
  if (at == std::string::npos) return keys;
  std::string list = message.substr(at + head.size());
  list.pop_back();
  for (std::size_t start = 0; start <= list.size();) {
    const auto comma = list.find(", ", start);
    keys.insert(list.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
    if (comma == std::string::npos) break;
    start = comma + 2;
  }
  return keys;
}

const SectionSpec* find_section(const std::string& id) {
  for (const SectionSpec& s : option_sections())
    if (s.id == id) return &s;
  return nullptr;
}

TEST(OptionListing, EverySectionsDefaultsAreAccepted) {
  for (const SectionSpec& s : option_sections()) {
    const Json doc = config_with(s, defaults_block(s));
    EXPECT_EQ(refusal(doc), "") << s.id << ": " << doc.dump();
  }
}

TEST(OptionListing, AnUnknownKeyIsRefusedAndTheReaderKnowsExactlyTheListedKeys) {
  for (const SectionSpec& s : option_sections()) {
    if (s.id == "strategy/budget") continue;  // its keys are taken out before the strategy reads the rest
    Json block = needed(s);
    for (auto it = s.select.begin(); it != s.select.end(); ++it) block[it.key()] = it.value();
    block["zz_not_an_option"] = 1;
    const std::string message = refusal(config_with(s, block));
    EXPECT_NE(message.find(s.pointer + "/zz_not_an_option: unknown key"), std::string::npos) << s.id << ": " << message;
    std::set<std::string> listed;
    for (const OptionSpec& o : s.options) listed.insert(o.key);
    for (auto it = s.select.begin(); it != s.select.end(); ++it) listed.insert(it.key());
    // Annealing hands the keys it does not know to the moves' strategy, which refuses them.
    if (!s.rest_key.empty()) {
      listed = {"type"};
      for (const OptionSpec& o : find_section(s.rest_sections.front().second)->options) listed.insert(o.key);
    }
    EXPECT_EQ(known_keys(message), listed) << s.id << ": " << message;
  }
}

TEST(OptionListing, TheRootListsEveryConfigSection) {
  std::set<std::string> root, sections(kConfigSections.begin(), kConfigSections.end());
  for (const OptionSpec& o : find_section("config")->options) root.insert(o.key);
  EXPECT_EQ(root, sections);
}

TEST(OptionListing, EveryChoiceIsAccepted) {
  for (const SectionSpec& s : option_sections())
    for (const OptionSpec& o : s.options)
      for (const std::string& c : o.choices) {
        Json block = defaults_block(s);
        block[o.key] = c;
        if (s.id == "blur" && c == "constant") block["border_value"] = 0.5;
        EXPECT_EQ(refusal(config_with(s, block)), "") << s.id << "/" << o.key << " = " << c;
      }
}

TEST(OptionListing, RangesAreTheReadersOwn) {
  // The first value outside each bounded range is refused naming the field. Ranges that hold
  // only with other keys' values (a frequency below fps / 2) are left to their readers' tests.
  for (const SectionSpec& s : option_sections())
    for (const OptionSpec& o : s.options) {
      if (o.type != OptionType::Integer && o.type != OptionType::Number) continue;
      if (o.key == "frequency" || o.key == "groups") continue;
      const bool integer = o.type == OptionType::Integer;
      auto refused = [&](double v) {
        Json block = defaults_block(s, o.key);
        block[o.key] = integer ? Json(static_cast<long long>(v)) : Json(v);
        return refusal(config_with(s, block)).find(s.pointer + "/" + o.key + " = ") != std::string::npos;
      };
      // Steps a float field still tells from its bound (frames' opacity is a float).
      if (o.range.has_min()) {
        EXPECT_TRUE(refused(o.range.min_exclusive ? o.range.min : o.range.min - (integer ? 1 : 1e-6)))
            << s.id << "/" << o.key;
      }
      if (o.range.has_max()) {
        EXPECT_TRUE(refused(o.range.max_exclusive ? o.range.max
                                                  : o.range.max + (integer ? 1 : std::max(1e-6, o.range.max * 1e-6))))
            << s.id << "/" << o.key;
      }
    }
}

TEST(OptionsCommand, PrintsJsonThatParsesAndListsEverySection) {
  const auto r = test::run_cli({"options", "--json"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Json j = Json::parse(r.out);
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["sections"].size(), option_sections().size());
  std::set<std::string> ids;
  for (const Json& s : j["sections"]) ids.insert(s["id"].get<std::string>());
  for (const char* id :
       {"config", "guide", "stop", "track", "strategy/budget", "strategy/cell_heuristic", "strategy/random_search",
        "strategy/simulated_annealing", "strategy/simulated_annealing/schedule", "strategy/ceres_refine",
        "strategy/ceres_refine/solver", "animation", "animation/group", "animation/instance", "frames", "blur",
        "export"})
    EXPECT_TRUE(ids.count(id)) << id;
  EXPECT_EQ(j, sections_json(option_sections()));
}

TEST(OptionsCommand, PrintsATableOfTheSectionsAsked) {
  const auto r = test::run_cli({"options", "strategy/cell_heuristic", "stop"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("strategy/cell_heuristic: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("candidates"), std::string::npos);
  EXPECT_NE(r.out.find("[1, 4096]"), std::string::npos);
  EXPECT_NE(r.out.find("stop: "), std::string::npos);
  EXPECT_EQ(r.out.find("random_search"), std::string::npos);
  const auto all = test::run_cli({"options", "strategy", "--json"});
  ASSERT_EQ(all.exit_code, 0) << all.err;
  const Json listing = Json::parse(all.out);  // kept: a range-for over a temporary's member dangles (ASan)
  for (const Json& s : listing["sections"]) EXPECT_EQ(s["id"].get<std::string>().rfind("strategy/", 0), 0u);
}

TEST(OptionsCommand, RefusesAnUnknownSection) {
  const auto r = test::run_cli({"options", "strategy/tabu"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_NE(r.err.find("lightplan: error: options: 'strategy/tabu': no such section (expected one of: config, "),
            std::string::npos)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
  EXPECT_EQ(test::run_cli({"options", "--json", "--markdown"}).exit_code, 2);
}

TEST(OptionsCommand, TheCommandsHelpPointsToIt) {
  for (const char* cmd : {"optimize", "animate", "export"}) {
    const auto r = test::run_cli({cmd, "--help"});
    EXPECT_NE(r.out.find("lightplan options"), std::string::npos) << cmd;
  }
}

}  // namespace
}  // namespace lp
