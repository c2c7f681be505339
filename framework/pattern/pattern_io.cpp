#include "framework/pattern/pattern_io.h"

#include <cmath>

#include "framework/core/error.h"
#include "framework/core/memory_budget.h"
#include "framework/core/output_file.h"
#include "framework/pattern/pattern_ids.h"
#include "framework/shape/builtin_shapes.h"

namespace lp {

namespace fs = std::filesystem;

std::size_t default_max_instances() { return static_cast<std::size_t>(memory_budget() / kBytesPerInstance); }

std::string resolve_shape_spec(const std::string& spec, const fs::path& base_dir, const std::string& source) {
  if (spec.empty())
    fail_input(source, "empty shape spec (expected builtin:NAME or a .gltf .glb .fbx .obj .dae .ply .stl .3ds path)");
  if (spec.rfind("builtin:", 0) == 0) {
    if (!is_builtin_shape(spec.substr(8)))
      fail_input(source, "unknown built-in shape '" + spec + "' (expected one of: " + builtin_shape_list() + ")");
    return spec;
  }
  fs::path p(spec);
  if (p.is_relative()) p = base_dir / p;
  return p.lexically_normal().string();
}

namespace {

Instance read_instance(const Json& j, const std::string& source, const std::string& ptr, const Pattern& p,
                       long long version, char& has_id) {
  ObjectReader in(j, source, ptr);
  Instance inst;
  inst.x = in.number("x");
  inst.y = in.number("y");
  inst.scale = in.number("scale");
  if (!(inst.scale > 0.0)) in.fail("scale", "must be > 0 (pixels)");
  // A placement a million pixels out is a typo or a hostile file, not a design: bounded, the
  // transforms and the exported scene stay far from overflow.
  if (!(std::abs(inst.x) <= kMaxPlacement)) in.fail("x", "must be within +-1000000 (pixels)");
  if (!(std::abs(inst.y) <= kMaxPlacement)) in.fail("y", "must be within +-1000000 (pixels)");
  if (!(inst.scale <= kMaxPlacement)) in.fail("scale", "must be <= 1000000 (pixels)");
  if (const Json* r = in.find("rotation")) {
    if (!r->is_array() || r->size() != 3) in.fail("rotation", "must be [rx, ry, rz] in degrees");
    for (int k = 0; k < 3; ++k)
      inst.rotation[k] = read_finite((*r)[k], source, pointer_join(in.pointer("rotation"), k));
  }
  const long long shape = in.integer("shape", 0);
  if (shape < 0 || shape >= static_cast<long long>(p.shapes.size()))
    in.fail("shape", "must index /shapes (0.." + std::to_string(p.shapes.size() - 1) + ")");
  inst.shape = static_cast<int>(shape);
  if (const Json* c = in.find("color")) {
    if (!c->is_array() || c->size() != 3) in.fail("color", "must be [r, g, b] with values in [0, 1]");
    for (int k = 0; k < 3; ++k) {
      const double v = read_finite((*c)[k], source, pointer_join(in.pointer("color"), k));
      if (v < 0.0 || v > 1.0)
        fail_input(source, pointer_join(in.pointer("color"), k) + " = " + quote_number(v) + ": must be in [0, 1]");
      inst.color[k] = static_cast<float>(v);
    }
  }
  if (const Json* id = in.find("id")) {
    if (version < 2) in.fail("id", "is a version-2 field (set \"version\": 2)");
    inst.id = read_instance_id(*id, source, in.pointer("id"));
    has_id = 1;
  }
  in.finish();
  return inst;
}

}  // namespace

Pattern pattern_from_json(const Json& doc, const std::string& source, const fs::path& base_dir,
                          const PatternLimits& limits) {
  ObjectReader root(doc, source, "");
  Pattern p;
  const std::string format = root.string("format", "lightplan-pattern");
  if (format != "lightplan-pattern") root.fail("format", "must be \"lightplan-pattern\"");
  const long long version = root.integer("version", kPatternFormatVersion);
  if (version < 1 || version > kPatternFormatVersion)
    root.fail("version", "unsupported pattern format version (this lightplan reads versions 1 to " +
                             std::to_string(kPatternFormatVersion) + ")");
  const long long w = root.integer("width"), h = root.integer("height");
  if (w < 1 || w > limits.max_side)
    root.fail("width", "must be an integer in [1, " + std::to_string(limits.max_side) + "]");
  if (h < 1 || h > limits.max_side)
    root.fail("height", "must be an integer in [1, " + std::to_string(limits.max_side) + "]");
  p.width = static_cast<int>(w);
  p.height = static_cast<int>(h);

  const Json* shapes = root.find("shapes");
  if (!shapes) fail_input(source, "/shapes: required list of shape specs is missing");
  if (!shapes->is_array() || shapes->empty()) root.fail("shapes", "must be a non-empty list of shape specs");
  for (std::size_t i = 0; i < shapes->size(); ++i) {
    const Json& s = (*shapes)[i];
    const std::string ptr = pointer_join("/shapes", i);
    if (!s.is_string()) fail_input(source, ptr + " = " + json_excerpt(s) + ": must be a string shape spec");
    p.shapes.push_back(resolve_shape_spec(s.get<std::string>(), base_dir, source + ": " + ptr));
  }

  const Json* instances = root.find("instances");
  if (!instances) fail_input(source, "/instances: required list is missing");
  if (!instances->is_array()) root.fail("instances", "must be a list of instances");
  if (instances->size() > limits.max_instances)
    root.fail("instances", "has " + std::to_string(instances->size()) + " instances, more than the limit of " +
                               std::to_string(limits.max_instances) + " (LIGHTPLAN_MEMORY_BUDGET, docs/limits.md)");
  p.instances.reserve(instances->size());
  std::vector<char> has_id(instances->size(), 0);
  for (std::size_t i = 0; i < instances->size(); ++i)
    p.instances.push_back(read_instance((*instances)[i], source, pointer_join("/instances", i), p, version, has_id[i]));
  check_instance_ids(p, has_id, source);
  if (const Json* g = root.find("groups")) {
    if (version < 2) root.fail("groups", "is a version-2 field (set \"version\": 2)");
    if (!p.has_ids && !p.instances.empty())
      root.fail("groups", "needs an \"id\" on every instance (stored groups key the motion by identity)");
    p.groups = read_motion_groups(*g, source, "/groups");
    p.has_ids = true;  // vacuously, for a pattern without instances
  }
  root.allow({"metadata"});  // free-form, for tools that annotate patterns
  root.finish();
  return p;
}

Pattern load_pattern(const fs::path& path, const PatternLimits& limits) {
  const Json doc = parse_json_file(path);
  const fs::path base = fs::absolute(path).parent_path();
  return pattern_from_json(doc, path.string(), base, limits);
}

std::vector<fs::path> pattern_inputs(const fs::path& path, const Pattern& pattern) {
  std::vector<fs::path> files = {path};
  for (const auto& s : pattern.shapes)
    if (s.rfind("builtin:", 0) != 0) files.push_back(s);
  return files;
}

Json pattern_to_json(const Pattern& p, const fs::path& base_dir) {
  Json doc;
  doc["format"] = "lightplan-pattern";
  // Without identities the file is version 1, so earlier readers still read it.
  doc["version"] = p.has_ids || !p.groups.empty() ? kPatternFormatVersion : 1;
  doc["width"] = p.width;
  doc["height"] = p.height;
  Json shapes = Json::array();
  const fs::path base = fs::absolute(base_dir).lexically_normal();
  for (const auto& s : p.shapes) {
    if (s.rfind("builtin:", 0) == 0) {
      shapes.push_back(s);
    } else {
      const fs::path rel = fs::path(s).lexically_relative(base);
      shapes.push_back(rel.empty() ? s : rel.string());
    }
  }
  doc["shapes"] = shapes;
  Json list = Json::array();
  for (const auto& i : p.instances) {
    list.push_back({{"x", i.x},
                    {"y", i.y},
                    {"scale", i.scale},
                    {"rotation", {i.rotation[0], i.rotation[1], i.rotation[2]}},
                    {"shape", i.shape},
                    {"color", {i.color[0], i.color[1], i.color[2]}}});
    if (p.has_ids) list.back()["id"] = i.id;
  }
  doc["instances"] = list;
  if (!p.groups.empty()) doc["groups"] = motion_groups_to_json(p.groups);
  return doc;
}

void save_pattern(const fs::path& path, const Pattern& pattern) {
  const fs::path folder = fs::absolute(path).parent_path();
  write_file_atomic(path, pattern_to_json(pattern, folder).dump(1) + "\n");
}

}  // namespace lp
