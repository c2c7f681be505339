#include "strategies/registry.h"

#include "framework/core/error.h"
#include "framework/core/option_collector.h"
#include "strategies/ceres_refine/ceres_refine.h"
#include "strategies/cell_heuristic/cell_heuristic.h"
#include "strategies/local_search/local_search.h"
#include "strategies/random_search/random_search.h"
#include "strategies/simulated_annealing/simulated_annealing.h"

namespace lp {

namespace {

using Factory = std::unique_ptr<Strategy> (*)(const Json&, const std::string&, const std::string&);

struct Entry {
  const char* name;
  const char* title;
  const char* help;
  Factory make;
  std::vector<SectionSpec> (*sections)(SectionSpec head);
};

template <class S>
Entry entry(const char* name, const char* title, const char* help) {
  return {name, title, help,
          [](const Json& j, const std::string& src, const std::string& ptr) -> std::unique_ptr<Strategy> {
            return std::make_unique<S>(S::Options::from_json(j, src, ptr));
          },
          [](SectionSpec head) { return collect_sections<typename S::Options>(std::move(head)); }};
}

const std::vector<Entry>& entries() {
  static const std::vector<Entry> list = {
      entry<CellHeuristic>(
          "cell_heuristic", "The paper's cell heuristics (Section 4.1)",
          "Create where a lattice cell needs light, delete, grow or shrink by the instance cells' g, perturb "
          "every instance; the best of K candidates replaces the reference if strictly better."),
      entry<RandomSearch>(
          "random_search", "Blind random search",
          "The paper's straightforward baseline: every candidate randomly adjusts every instance and randomly "
          "adds or deletes instances, without looking at the picture."),
      entry<SimulatedAnnealing>(
          "simulated_annealing", "Simulated annealing",
          "Metropolis acceptance of the best of K candidates at a scheduled temperature; every other key "
          "is an option of the moves' strategy (random_search or cell_heuristic)."),
      entry<LocalSearch>(
          "local_search", "Local search (the default)",
          "One-instance moves (add, delete, move, rotate, tilt, scale, shape), many per iteration, each "
          "scored incrementally from the pixels it touches; greedy or annealed acceptance, non-overlapping "
          "improving moves accepted together."),
      entry<CeresRefine>(
          "ceres_refine", "Ceres refinement",
          "Ceres Solver refines the scales (and optionally centres) of a given pattern on a smooth surrogate "
          "of z; kept only if z did not rise. Finishes by itself."),
  };
  return list;
}

}  // namespace

std::vector<SectionSpec> strategy_option_sections() {
  std::vector<SectionSpec> out = stage_budget_sections();
  for (const auto& e : entries()) {
    const std::string id = std::string("strategy/") + e.name;
    for (auto& s :
         e.sections({.id = id, .pointer = "/strategy", .title = e.title, .help = e.help, .select = {{"type", e.name}}}))
      out.push_back(std::move(s));
  }
  return out;
}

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

std::unique_ptr<Pipeline> make_pipeline(const Json& value, const std::string& source, const std::string& pointer) {
  std::vector<Pipeline::Stage> stages;
  auto add = [&](const Json& block, const std::string& ptr, bool needs_budget) {
    if (!block.is_object())
      fail_input(source, ptr + " = " + json_excerpt(block) + ": must be a strategy object {\"type\": ...}");
    Json rest = block;
    Pipeline::Stage st;
    st.budget = read_stage_budget(rest, source, ptr);
    st.strategy = make_strategy(rest, source, ptr);
    if (needs_budget && !st.budget.limits_given() && !st.strategy->finishes_by_itself())
      fail_input(source, ptr + ": stage \"" + st.strategy->name() +
                             "\" has no budget (give it max_seconds, max_iterations or max_evaluations)");
    st.options_json = block.dump();
    stages.push_back(std::move(st));
  };
  if (value.is_array()) {
    if (value.empty()) fail_input(source, pointer + ": must list at least one strategy");
    for (std::size_t k = 0; k < value.size(); ++k) add(value[k], pointer_join(pointer, k), true);
  } else {
    add(value, pointer, false);
  }
  return std::make_unique<Pipeline>(std::move(stages));
}

}  // namespace lp
