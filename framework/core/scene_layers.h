#pragma once
// A scene's layers (issue #6; the paper's Buddha scene, Figure 9, is two leaf layers blurred by
// different amounts). A config may hold
//
//   "layers": [{"name": "far", "blur": {"distance_px": 900}}, {"name": "near", "shapes": [...]}]
//
// Each layer is a JSON merge patch (RFC 7396) onto the root config without "layers": a layer
// says only what differs, and "blur": null in a layer removes the root's blur for that layer.
// One exception: a layer's colouring in "frames" (palette, color_range or foreground) replaces
// the root's colouring as a whole, since two colourings cannot be combined; likewise a layer's
// "blur" of the other kind (a filter image where the root has a disk, or back) replaces the
// root's block.
//
// Keys a layer may hold: name, guide, shapes, seed, strategy, stop, track, animation, blur, and
// in "frames" only palette, color_range, foreground, opacity and blend. Everything else (size,
// threads, export, the frames' background, mask, format, names and video settings) is
// scene-wide and set at the root; a layer naming it is an error.
//
// Names: [A-Za-z0-9_-], at most 32 characters, unique; "layer<k>" when not given. Seeds: layer 0
// keeps the root's seed, so a one-layer scene is the plain config; layer k > 0 without a seed of
// its own gets one derived from (root seed, k), and likewise for a seed the root's "animation"
// block names, so layers never share random streams.
// Layers are optimized one after another and composited in order, the first at the bottom.
#include <cstdint>
#include <string>
#include <vector>

#include "framework/core/json_reader.h"

namespace lp {

inline constexpr int kMaxLayers = 16;

struct LayerConfig {
  int index = 0;
  std::string name;    // "" for a config without "layers"
  std::string source;  // for messages: "config.json", or "config.json /layers/1" for a layer
  Json doc;            // the root merged with the layer, without "layers"
};

// True if the root has a "layers" member (of any type: expand_layers checks it).
bool has_layers(const Json& root);

// One entry for a plain config (its document unchanged), else one per layer. InputError, naming
// the field, for a "layers" that is not a non-empty list of at most kMaxLayers objects, unknown
// or scene-wide keys in a layer, and bad or repeated names.
std::vector<LayerConfig> expand_layers(const Json& root, const std::string& source);

// The seed of layer `index` (> 0) of a scene whose root seed is `root_seed`; in [0, 2^63).
std::uint64_t derived_layer_seed(std::uint64_t root_seed, int index);

}  // namespace lp
