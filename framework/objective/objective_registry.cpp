#include "framework/objective/objective_registry.h"

#include "framework/core/error.h"
#include "framework/objective/density.h"
#include "framework/objective/mean_abs_difference.h"

namespace lp {

namespace {

struct Entry {
  const char* name;
  void (*read)(ObjectReader& r, ObjectiveConfig& c);
  std::unique_ptr<Objective> (*make)(const ObjectiveConfig& c, const Image& guide, ShapeSet shapes);
};

const std::vector<Entry>& entries() {
  static const std::vector<Entry> list = {
      {"mean_abs", [](ObjectReader&, ObjectiveConfig&) {},
       [](const ObjectiveConfig&, const Image& guide, ShapeSet shapes) -> std::unique_ptr<Objective> {
         return std::make_unique<MeanAbsDifference>(guide, std::move(shapes));
       }},
      {"density",
       [](ObjectReader& r, ObjectiveConfig& c) {
         c.sigma = r.number("sigma", DensityObjective::kDefaultSigma);
         if (!(c.sigma > 0.0 && c.sigma <= DensityObjective::kMaxSigma))
           r.fail("sigma", "must be in (0, " + quote_number(DensityObjective::kMaxSigma) + "] (pixels)");
       },
       [](const ObjectiveConfig& c, const Image& guide, ShapeSet shapes) -> std::unique_ptr<Objective> {
         return std::make_unique<DensityObjective>(guide, std::move(shapes), c.sigma);
       }},
  };
  return list;
}

const Entry& find(const std::string& type) {
  for (const auto& e : entries())
    if (type == e.name) return e;
  throw std::logic_error("no objective " + type);
}

}  // namespace

std::vector<std::string> objective_names() {
  std::vector<std::string> names;
  for (const auto& e : entries()) names.emplace_back(e.name);
  return names;
}

ObjectiveConfig read_objective(const Json& block, const std::string& source, const std::string& pointer) {
  if (!block.is_object())
    fail_input(source, pointer + " = " + json_excerpt(block) + ": must be an object {\"type\": \"mean_abs\", ...}");
  ObjectReader r(block, source, pointer);
  ObjectiveConfig c;
  c.block = block;
  c.type = r.string("type", kDefaultObjective);
  bool known = false;
  for (const auto& e : entries()) known = known || c.type == e.name;
  if (!known) {
    std::string names;
    for (const auto& n : objective_names()) names += (names.empty() ? "" : ", ") + n;
    r.fail("type", "unknown objective (expected one of: " + names + ")");
  }
  find(c.type).read(r, c);
  r.finish();
  return c;
}

std::unique_ptr<Objective> make_objective(const ObjectiveConfig& config, const Image& guide, ShapeSet shapes) {
  return find(config.type).make(config, guide, std::move(shapes));
}

}  // namespace lp
