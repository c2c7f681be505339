#include "strategies/registry.h"

#include "framework/core/error.h"
#include "strategies/cell_heuristic/cell_heuristic.h"

namespace lp {

namespace {

using Factory = std::unique_ptr<Strategy> (*)(const Json&, const std::string&, const std::string&);

struct Entry {
  const char* name;
  Factory make;
};

const std::vector<Entry>& entries() {
  static const std::vector<Entry> list = {
      {"cell_heuristic",
       [](const Json& j, const std::string& src, const std::string& ptr) -> std::unique_ptr<Strategy> {
         return std::make_unique<CellHeuristic>(CellHeuristic::Options::from_json(j, src, ptr));
       }},
  };
  return list;
}

}  // namespace

std::vector<std::string> strategy_names() {
  std::vector<std::string> names;
  for (const auto& e : entries()) names.emplace_back(e.name);
  return names;
}

std::unique_ptr<Strategy> make_strategy(const Json& block, const std::string& source, const std::string& pointer) {
  ObjectReader r(block, source, pointer);
  const std::string type = r.string("type", kDefaultStrategy);
  for (const auto& e : entries())
    if (type == e.name) return e.make(block, source, pointer);
  std::string known;
  for (const auto& n : strategy_names()) known += (known.empty() ? "" : ", ") + n;
  r.fail("type", "unknown strategy (expected one of: " + known + ")");
}

}  // namespace lp
