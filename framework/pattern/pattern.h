#pragma once
// A shape pattern: instances of elemental shapes on the image plane. This is also the public
// pattern file format (docs/pattern-format.md); the field names here are the file's.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace lp {

struct Instance {
  double x = 0.0;  // centre, pixels, origin top-left, y down
  double y = 0.0;
  double scale = 1.0;                             // pixels: the on-screen size of the unit shape (largest bbox side 1)
  std::array<double, 3> rotation{0.0, 0.0, 0.0};  // degrees about the model's x, y, z axes; rz turns in the image plane
  int shape = 0;                                  // index into Pattern::shapes
  std::array<float, 3> color{1.0f, 1.0f, 1.0f};   // linear-free display values in [0, 1]
  // The instance's identity when Pattern::has_ids (otherwise 0 and its index stands in): its
  // motion is keyed by it, so it survives moves, scale and shape changes and others' deletions.
  std::uint64_t id = 0;

  bool operator==(const Instance&) const = default;
};

// Group centres found before optimization from the guide's light (framework/animate/guide_groups.h).
// An instance's group is drawn from its fuzzy C-means membership at its own centre against these,
// so no instance's group depends on the others (docs/animation.md, "Which motion a file gets").
struct MotionGroups {
  double fuzzifier = 2.0;
  std::vector<std::array<double, 2>> centres;  // pixels; empty: none stored
  bool empty() const { return centres.empty(); }
  bool operator==(const MotionGroups&) const = default;
};

struct Pattern {
  int width = 0;  // render size, pixels
  int height = 0;
  // Shape specs: "builtin:triangle" | "builtin:square" | "builtin:circle" | "builtin:leaf" or a
  // .gltf/.glb path. Paths are kept absolute in memory and written relative to the file.
  std::vector<std::string> shapes;
  std::vector<Instance> instances;
  bool has_ids = false;  // every instance's id is its identity (distinct); otherwise ids are the indices
  MotionGroups groups;   // stored motion groups (need has_ids)
};

// Version 2 added the optional instance ids and motion groups; a pattern with neither is written
// as version 1, which every earlier reader reads.
inline constexpr int kPatternFormatVersion = 2;
// Ids stay exactly representable as doubles (JSON readers, numpy float columns).
inline constexpr std::uint64_t kMaxInstanceId = (std::uint64_t{1} << 53) - 1;

// The identity motion (stored groups and ids) rather than the index-keyed one of version 1.
inline bool has_identity_motion(const Pattern& p) { return p.has_ids && !p.groups.empty(); }
// The id a new instance gets: one above every id the pattern holds (0 for an empty one).
std::uint64_t next_instance_id(const Pattern& p);
// Gives a pattern without ids its indices as ids (then has_ids); a pattern with ids is unchanged.
void ensure_ids(Pattern& p);

}  // namespace lp
