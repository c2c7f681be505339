#pragma once
// The one explicit list of objectives, as strategies/registry.h is of strategies: an objective is
// made by name from the config's "objective" block, {"type": NAME, ...options} (no "type": the
// default below). Each objective declares its options once, in its Options' describe(); the
// reader, `lightplan options objective/NAME`, docs/options.md and the studio's controls all come
// from it. An unknown type or option, or a bad value, is an InputError naming the JSON pointer.
// Adding an objective: CONTRIBUTING.md.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "framework/core/json_reader.h"
#include "framework/core/option_spec.h"
#include "framework/image/image.h"
#include "framework/objective/objective.h"
#include "framework/shape/shape.h"

namespace lp {

// Grey read as density, black and white kept crisp (docs/objectives.md); "mean_abs" is the
// paper's z, by name.
inline constexpr const char* kDefaultObjective = "density";

// A checked "objective" block: read before the guide is loaded, so a bad block fails early; the
// objective reads it again when it is made, with the render it needs for checks of its own.
struct ObjectiveConfig {
  std::string type = kDefaultObjective;
  Json block = Json::object();  // as given (recorded in the run file with the config)
  std::string source{};         // where the block was read, for messages at make_objective
  std::string pointer = "/objective";
  // The config's "animation" block (null: none) and top-level seed, for an objective of the
  // moving pattern (in_motion); set by the caller that read the whole config.
  Json animation{};
  std::uint64_t seed = 1;
};

// `block` is the value found at `pointer` in `source` (an object).
ObjectiveConfig read_objective(const Json& block, const std::string& source, const std::string& pointer);

// The objective for a guide (1 channel at the render size) and the pattern's shapes. An option
// the render size refuses (a blur wider than the frame) is an InputError naming the field.
std::unique_ptr<Objective> make_objective(const ObjectiveConfig& config, const Image& guide, ShapeSet shapes);

// Of make_objective's checks, those that need only the render's size, for a caller that knows
// the size before it reads the guide (the studio's config check); in_motion's are its base's.
void check_objective_render(const ObjectiveConfig& config, int width, int height);

std::vector<std::string> objective_names();

// Every objective's options: "objective/<name>" at "/objective", selected by {"type": name}.
std::vector<SectionSpec> objective_option_sections();

}  // namespace lp
