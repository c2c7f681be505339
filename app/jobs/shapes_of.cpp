#include "app/jobs/shapes_of.h"

#include <map>

#include "framework/core/error.h"
#include "framework/core/json_reader.h"
#include "framework/render/shape_loader.h"

namespace lp {

ShapeSet load_shapes_of(const std::vector<std::string>& specs, const std::string& source, const WarnFn& warn) {
  require_warn_sink(warn, "load_shapes_of");
  ShapeSet set;
  std::map<std::string, ShapePtr> seen;
  for (std::size_t k = 0; k < specs.size(); ++k) {
    auto it = seen.find(specs[k]);
    if (it == seen.end()) {
      ShapeSet one;
      try {
        one = load_shapes({specs[k]});
      } catch (const InputError& e) {
        throw InputError(source + ": " + pointer_join("/shapes", k) + ": " + e.what());
      }
      for (const auto& w : one.front()->warnings) warn(w);
      it = seen.emplace(specs[k], one.front()).first;
    }
    set.push_back(it->second);
  }
  return set;
}

}  // namespace lp
