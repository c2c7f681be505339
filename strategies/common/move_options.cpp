#include "strategies/common/move_options.h"

#include <utility>

#include "strategies/common/options.h"

namespace lp {

void MoveOptions::read(ObjectReader& r) {
  initial_count = read_int_in(r, "initial_count", initial_count, 0, 1'000'000);
  max_instances = read_int_in(r, "max_instances", max_instances, 1, 1'000'000);
  for (auto [key, field] : {std::pair{"scale_min", &scale_min}, {"scale_max", &scale_max}, {"scale_step", &scale_step},
                            {"offset_sigma", &offset_sigma}, {"rotation_sigma", &rotation_sigma},
                            {"tilt_sigma", &tilt_sigma}, {"tilt_max", &tilt_max},
                            {"perturb_probability", &perturb_probability}})
    *field = r.number(key, *field);
}

void MoveOptions::validate(const std::string& source, const std::string& pointer) const {
  auto bad = [&](const char* key, double v, const std::string& what) { fail_option(source, pointer, key, v, what); };
  if (initial_count > max_instances)
    bad("initial_count", initial_count, "must be <= max_instances (" + std::to_string(max_instances) + ")");
  if (!(scale_min > 0.0)) bad("scale_min", scale_min, "must be > 0");
  if (!(scale_max >= scale_min)) bad("scale_max", scale_max, "must be >= scale_min (" + quote_number(scale_min) + ")");
  if (!(scale_step >= 0.0 && scale_step < 1.0)) bad("scale_step", scale_step, "must be in [0, 1)");
  if (!(offset_sigma >= 0.0)) bad("offset_sigma", offset_sigma, "must be >= 0");
  if (!(rotation_sigma >= 0.0)) bad("rotation_sigma", rotation_sigma, "must be >= 0");
  if (!(tilt_sigma >= 0.0)) bad("tilt_sigma", tilt_sigma, "must be >= 0");
  if (!(tilt_max >= 0.0 && tilt_max < 90.0)) bad("tilt_max", tilt_max, "must be in [0, 90)");
  if (!(perturb_probability >= 0.0 && perturb_probability <= 1.0))
    bad("perturb_probability", perturb_probability, "must be in [0, 1]");
}

}  // namespace lp
