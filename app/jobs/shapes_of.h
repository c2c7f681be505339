#pragma once
// The shapes a config or pattern names, as every front end loads them.
#include <string>
#include <vector>

#include "app/jobs/job_warnings.h"
#include "framework/shape/shape.h"

namespace lp {

// Loads the shapes `source` names at /shapes/k ("p.json", "cfg.json"), each spec once, and says
// their warnings to `warn`. A shape's error names the field too: "p.json: /shapes/1: leaf.glb: not
// a GLB file".
ShapeSet load_shapes_of(const std::vector<std::string>& specs, const std::string& source, const WarnFn& warn);

}  // namespace lp
