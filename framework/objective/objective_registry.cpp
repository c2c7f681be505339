#include "framework/objective/objective_registry.h"

#include "framework/animate/in_motion_objective.h"
#include "framework/core/error.h"
#include "framework/core/option_collector.h"
#include "framework/core/option_reader.h"
#include "framework/objective/density.h"
#include "framework/objective/mean_abs_difference.h"

namespace lp {

namespace {

struct Entry {
  const char* name;
  const char* title;
  const char* help;
  void (*check)(const Json& block, const std::string& source, const std::string& pointer);
  std::unique_ptr<Objective> (*make)(const ObjectiveConfig& c, const Image& guide, ShapeSet shapes);
  void (*check_render)(const ObjectiveConfig& c, int width, int height);
  std::vector<SectionSpec> (*sections)(SectionSpec head);
  std::vector<ObjectiveConfig> (*nested)(const ObjectiveConfig& c);
};

// An objective O has `struct Options` with describe(), and a constructor (guide, shapes,
// options) or a static make(guide, shapes, options[, config]) that may choose another
// implementation (or read the config's other sections).
// Options that depend on the render say so in an optional `check_render(width, height, source,
// pointer)`; what one key cannot check alone, in an optional `validate(source, pointer)`, which
// runs whenever the block is read, so a command that reads the block without making the
// objective (animate) refuses what optimize refuses. An objective made around others (in_motion
// around its base) names their blocks in an optional static `nested_objectives(config)`, so the
// checks that need only the render's size reach them too.
template <class Options>
Options read_objective_options(const Json& block, const std::string& source, const std::string& pointer) {
  Options o = read_options<Options>(block, source, pointer, {"type"});
  if constexpr (requires { o.validate(source, pointer); }) o.validate(source, pointer);
  return o;
}

template <class Options>
void check_render_of(const Options& o, const ObjectiveConfig& c, int width, int height) {
  if constexpr (requires { o.check_render(width, height, c.source, c.pointer); })
    o.check_render(width, height, c.source, c.pointer);
}

template <class O>
Entry entry(const char* name, const char* title, const char* help) {
  using Options = typename O::Options;
  return {name,
          title,
          help,
          [](const Json& block, const std::string& source, const std::string& pointer) {
            (void)read_objective_options<Options>(block, source, pointer);
          },
          [](const ObjectiveConfig& c, const Image& guide, ShapeSet shapes) -> std::unique_ptr<Objective> {
            const Options o = read_objective_options<Options>(c.block, c.source, c.pointer);
            check_render_of(o, c, guide.width, guide.height);
            if constexpr (requires { O::make(guide, std::move(shapes), o, c); })
              return O::make(guide, std::move(shapes), o, c);
            else if constexpr (requires { O::make(guide, std::move(shapes), o); })
              return O::make(guide, std::move(shapes), o);
            else return std::make_unique<O>(guide, std::move(shapes), o);
          },
          [](const ObjectiveConfig& c, int width, int height) {
            check_render_of(read_objective_options<Options>(c.block, c.source, c.pointer), c, width, height);
          },
          [](SectionSpec head) { return collect_sections<Options>(std::move(head)); },
          [](const ObjectiveConfig& c) -> std::vector<ObjectiveConfig> {
            if constexpr (requires { O::nested_objectives(c); }) return O::nested_objectives(c);
            else return {};
          }};
}

const std::vector<Entry>& entries() {
  static const std::vector<Entry> list = {
      entry<MeanAbsDifference>(
          "mean_abs", "The paper's z",
          "Mean absolute difference between the guide and the binary white-on-black render "
          "(Section 4); a grey below 0.5 is best left dark, one above filled. Its lower bound is z_LB."),
      entry<DensityObjective>(
          "density", "Blurred density",
          "Mean absolute difference between the guide and the render, both blurred by a Gaussian: a "
          "grey is best matched by a density of shapes (docs/objectives.md)."),
      entry<InMotionObjective>(
          "in_motion", "The pattern in motion",
          "A base objective averaged over frames of the looping motion `lightplan animate` plays (the "
          "config's \"animation\" block, the default motion without one): optimizes the animation the audience sees "
          "(docs/animation.md)."),
  };
  return list;
}

const Entry* find(const std::string& type) {
  for (const auto& e : entries())
    if (type == e.name) return &e;
  return nullptr;
}

}  // namespace

void check_objective_render(const ObjectiveConfig& config, int width, int height) {
  const Entry* e = find(config.type);
  if (!e) throw std::logic_error("check_objective_render: no objective " + config.type);
  e->check_render(config, width, height);
  for (const ObjectiveConfig& n : e->nested(config)) check_objective_render(n, width, height);
}

std::vector<std::string> objective_names() {
  std::vector<std::string> names;
  for (const auto& e : entries()) names.emplace_back(e.name);
  return names;
}

std::vector<SectionSpec> objective_option_sections() {
  std::vector<SectionSpec> out;
  for (const auto& e : entries())
    for (auto& s : e.sections({.id = std::string("objective/") + e.name,
                   .pointer = "/objective",
                   .title = e.title,
                   .help = e.help,
                   .select = {{"type", e.name}}}))
      out.push_back(std::move(s));
  return out;
}

ObjectiveConfig read_objective(const Json& block, const std::string& source, const std::string& pointer) {
  if (!block.is_object())
    fail_input(source, pointer + " = " + json_excerpt(block) + ": must be an object {\"type\": \"" + kDefaultObjective +
                           "\", ...}");
  ObjectReader r(block, source, pointer);
  ObjectiveConfig c{.type = r.string("type", kDefaultObjective), .block = block, .source = source, .pointer = pointer};
  const Entry* e = find(c.type);
  if (!e) {
    std::string names;
    for (const auto& n : objective_names()) names += (names.empty() ? "" : ", ") + n;
    r.fail("type", "unknown objective (expected one of: " + names + ")");
  }
  e->check(block, source, pointer);
  return c;
}

std::unique_ptr<Objective> make_objective(const ObjectiveConfig& config, const Image& guide, ShapeSet shapes) {
  const Entry* e = find(config.type);
  if (!e) throw std::logic_error("make_objective: no objective " + config.type);
  return e->make(config, guide, std::move(shapes));
}

}  // namespace lp
