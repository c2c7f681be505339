#pragma once
// The option specs the page builds its controls from: sections of {key, type, default, min, max,
// min_exclusive, max_exclusive, choices, unit, help}, the shape `lightplan options --json` gives.
#include "framework/core/json_reader.h"

namespace lp::studio {

Json option_specs();

}  // namespace lp::studio
