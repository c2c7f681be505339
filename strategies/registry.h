#pragma once
// The one explicit list of strategies (no self-registering statics: the linker drops them from
// static libraries). A strategy is made from its JSON block, {"type": NAME, ...options}; an
// unknown type or an unknown option is an InputError naming the JSON pointer.
#include <memory>
#include <string>
#include <vector>

#include "framework/core/json_reader.h"
#include "framework/core/option_spec.h"
#include "framework/optimize/strategy.h"
#include "strategies/pipeline/pipeline.h"

namespace lp {

// `block` is the config's "strategy" object found at `pointer` ("/strategy") in `source`.
// A missing "type" means the default, "local_search": the best of the strategies at 10 s on the
// bundled guides (benchmarks/RESULTS.md, "Strategies at equal wall time"). "cell_heuristic" is the
// paper's, by name.
std::unique_ptr<Strategy> make_strategy(const Json& block, const std::string& source, const std::string& pointer);

// The config's "strategy" value: one block, or a list of stage blocks (strategies/pipeline).
// In a list every stage needs a budget unless its strategy finishes by itself.
std::unique_ptr<Pipeline> make_pipeline(const Json& value, const std::string& source, const std::string& pointer);

std::vector<std::string> strategy_names();

// Every strategy's options, "strategy/<name>" at "/strategy" selected by {"type": name} (and the
// sections of their nested objects), after "strategy/budget", the keys any strategy block takes.
std::vector<SectionSpec> strategy_option_sections();
inline constexpr const char* kDefaultStrategy = "local_search";

}  // namespace lp
