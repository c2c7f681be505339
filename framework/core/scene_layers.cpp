#include "framework/core/scene_layers.h"

#include <algorithm>
#include <set>

#include "framework/core/error.h"
#include "framework/core/rng.h"

namespace lp {

namespace {

constexpr const char* kLayerKeys[] = {"name", "guide", "shapes",    "seed",   "objective", "strategy",
                                      "stop", "track", "animation", "frames", "blur"};
constexpr const char* kLayerFrameKeys[] = {"palette", "color_range", "foreground", "opacity", "blend"};
constexpr const char* kColouring[] = {"palette", "color_range", "foreground"};

template <std::size_t N>
bool among(const std::string& key, const char* const (&keys)[N]) {
  return std::any_of(std::begin(keys), std::end(keys), [&](const char* k) { return key == k; });
}

template <std::size_t N>
std::string listing(const char* const (&keys)[N]) {
  std::string s;
  for (const char* k : keys) s += (s.empty() ? "" : ", ") + std::string(k);
  return s;
}

bool good_name(const std::string& name) {
  if (name.empty() || name.size() > 32) return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
  });
}

}  // namespace

bool has_layers(const Json& root) { return root.is_object() && root.contains("layers"); }

std::uint64_t derived_layer_seed(std::uint64_t root_seed, int index) {
  return mix64(mix64(root_seed ^ 0x4c41594552ULL) + static_cast<std::uint64_t>(index) * 0x9e3779b97f4a7c15ULL) >> 1;
}

std::vector<LayerConfig> expand_layers(const Json& root, const std::string& source) {
  if (!has_layers(root)) return {LayerConfig{0, "", source, root}};
  const Json& list = root["layers"];
  if (!list.is_array() || list.empty() || list.size() > static_cast<std::size_t>(kMaxLayers))
    fail_input(source, "/layers = " + json_excerpt(list) + ": must be a list of 1 to " + std::to_string(kMaxLayers) +
                           " layer objects");
  Json base = root;
  base.erase("layers");
  std::uint64_t root_seed = 1;
  if (base.contains("seed") && base["seed"].is_number_integer() && base["seed"].get<long long>() >= 0)
    root_seed = base["seed"].get<std::uint64_t>();  // a bad root seed is reported by the readers

  std::vector<LayerConfig> out;
  std::set<std::string> names;
  for (std::size_t k = 0; k < list.size(); ++k) {
    const std::string ptr = pointer_join("/layers", k);
    const Json& layer = list[k];
    if (!layer.is_object()) fail_input(source, ptr + " = " + json_excerpt(layer) + ": must be an object (a layer)");
    for (auto it = layer.begin(); it != layer.end(); ++it) {
      if (among(it.key(), kLayerKeys)) continue;
      const bool scene = it.key() == "size" || it.key() == "threads" || it.key() == "export" || it.key() == "layers";
      fail_input(source, pointer_join(ptr, it.key()) +
                             (scene ? ": is scene-wide; set it at the root, not in a layer"
                                    : ": unknown layer key (expected one of: " + listing(kLayerKeys) + ")"));
    }
    LayerConfig c;
    c.index = static_cast<int>(k);
    c.name = "layer" + std::to_string(k);
    if (layer.contains("name")) {
      const Json& n = layer["name"];
      if (!n.is_string() || !good_name(n.get<std::string>()))
        fail_input(source, pointer_join(ptr, "name") + " = " + json_excerpt(n) +
                               ": must be 1 to 32 characters of A-Z, a-z, 0-9, '_' and '-'");
      c.name = n.get<std::string>();
    }
    if (!names.insert(c.name).second)
      fail_input(source, pointer_join(ptr, "name") + " = \"" + c.name + "\": another layer has this name");
    c.source = source + " " + ptr;

    Json patch = layer;
    patch.erase("name");
    c.doc = base;
    if (patch.contains("frames") && patch["frames"].is_object()) {
      const Json& f = patch["frames"];
      for (auto it = f.begin(); it != f.end(); ++it)
        if (!among(it.key(), kLayerFrameKeys))
          fail_input(source, pointer_join(pointer_join(ptr, "frames"), it.key()) +
                                 ": is scene-wide; a layer's frames may hold only " + listing(kLayerFrameKeys));
      const bool recolours =
          std::any_of(std::begin(kColouring), std::end(kColouring), [&](const char* key) { return f.contains(key); });
      if (recolours && c.doc.contains("frames") && c.doc["frames"].is_object())
        for (const char* key : kColouring) c.doc["frames"].erase(key);
    }
    // A layer switching the blur's kind (a disk to a filter image or back) replaces the block.
    auto kind = [](const Json& b) {
      return !b.is_object()                                        ? 0
             : b.contains("filter_image")                          ? 2
             : b.contains("distance_px") || b.contains("distance") ? 1
                                                                   : 0;
    };
    if (patch.contains("blur") && c.doc.contains("blur") && kind(patch["blur"]) && kind(c.doc["blur"]) &&
        kind(patch["blur"]) != kind(c.doc["blur"]))
      c.doc.erase("blur");
    c.doc.merge_patch(patch);
    if (k > 0 && !layer.contains("seed")) c.doc["seed"] = derived_layer_seed(root_seed, c.index);
    // The same for a seed the root's "animation" block names: layers never sway in step.
    const bool own_animation_seed =
        layer.contains("animation") && layer["animation"].is_object() && layer["animation"].contains("seed");
    if (k > 0 && !own_animation_seed && c.doc.contains("animation") && c.doc["animation"].is_object() &&
        c.doc["animation"].contains("seed") && c.doc["animation"]["seed"].is_number_unsigned())
      c.doc["animation"]["seed"] = derived_layer_seed(c.doc["animation"]["seed"].get<std::uint64_t>(), c.index);
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace lp
