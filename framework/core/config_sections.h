#pragma once
// The top-level sections of a lightplan config file. Each command reads the sections it uses with
// its own strict reader and lets the others through, so one config can drive optimize, animate
// and export; a key that is in no section is an error everywhere.
#include <initializer_list>

namespace lp {

// "guide":     {"path", "channel", "invert", "aspect", "max_side"}      (framework/optimize)
// "size":      [width, height] or omitted (the guide fitted within 512)   (framework/optimize)
// "shapes":    ["builtin:circle", "leaf.glb", ...]                        (framework/optimize)
// "seed", "threads"                                                       (framework/optimize)
// "objective": {"type": "mean_abs"} (the default) or {"type": "density", "sigma"}
//                                                       (framework/objective/objective_registry.h)
// "strategy":  {"type": "local_search", ...} or a list of stages       (strategies/)
// "stop":      {"z0", "max_seconds", "max_iterations", "max_evaluations"} (framework/optimize)
// "track":     {"pattern_every", "preview", "preview_every_s"}           (framework/track)
// "animation": fps, excitation, groups and motion                         (framework/animate)
// "frames":    colours, background, mask, output format, video settings   (framework/animate)
// "blur":      soft-shadow kernel: {"distance_px" | "distance" + "pixel_size", "theta_deg"}
//              or {"filter_image", "radius_px"}; "border", "border_value"   (framework/post/blur.h)
// "layers":    [{"name", and the sections above that differ}, ...]: several patterns, each
//              optimized on its own and composited in order   (framework/core/scene_layers.h)
// "export":    DCC export settings                                        (framework/export)
// "metadata":  free-form, never read
inline constexpr std::initializer_list<const char*> kConfigSections = {
    "guide", "size",      "shapes", "seed", "threads", "objective", "strategy", "stop",
    "track", "animation", "frames", "blur", "layers",  "export",    "metadata"};

}  // namespace lp
