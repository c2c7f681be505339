#pragma once
// The one explicit list of objectives, made by name from the config's "objective" block,
// {"type": NAME, ...options} (absent: {"type": "mean_abs"}, the paper's z). Each objective
// documents its options at the top of its header. An unknown type or option, or a bad value, is
// an InputError naming the JSON pointer.
#include <memory>
#include <string>
#include <vector>

#include "framework/core/json_reader.h"
#include "framework/image/image.h"
#include "framework/objective/objective.h"
#include "framework/shape/shape.h"

namespace lp {

inline constexpr const char* kDefaultObjective = "mean_abs";

// A checked "objective" block: read before the guide is loaded, so a bad block fails early.
struct ObjectiveConfig {
  std::string type = kDefaultObjective;
  Json block = Json::object();  // as given (recorded in the run file with the config)
  double sigma = 0.0;           // density: Gaussian sigma, pixels
};

// `block` is the value found at `pointer` in `source` (an object).
ObjectiveConfig read_objective(const Json& block, const std::string& source, const std::string& pointer);

// The objective for a guide (1 channel at the render size) and the pattern's shapes.
std::unique_ptr<Objective> make_objective(const ObjectiveConfig& config, const Image& guide, ShapeSet shapes);

std::vector<std::string> objective_names();

}  // namespace lp
