#pragma once
// Options several commands share, declared and read in one place.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "app/cli/args.h"
#include "framework/image/guide.h"

namespace lp::cli {

void add_guide_options(Args& args);
GuideOptions read_guide_options(const Args& args);

// A seed: an integer in [0, 2^64 - 1], as the config's "seed" takes.
std::uint64_t parse_seed(const std::string& text, const std::string& flag);

// "r,g,b" with components in [0, 1], or "#rrggbb".
std::array<float, 3> parse_color(const std::string& text, const std::string& flag);

}  // namespace lp::cli
