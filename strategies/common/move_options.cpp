#include "strategies/common/move_options.h"

#include "strategies/common/options.h"

namespace lp {

void MoveOptions::validate(const std::string& source, const std::string& pointer) const {
  auto bad = [&](const char* key, double v, const std::string& what) { fail_option(source, pointer, key, v, what); };
  if (initial_count > max_instances)
    bad("initial_count", initial_count, "must be <= max_instances (" + std::to_string(max_instances) + ")");
  if (!(scale_max >= scale_min)) bad("scale_max", scale_max, "must be >= scale_min (" + quote_number(scale_min) + ")");
}

}  // namespace lp
