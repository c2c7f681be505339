#include "strategies/common/moves.h"

#include <algorithm>

namespace lp {

double wrap_degrees(double a) {
  if (a >= 180.0) a -= 360.0;
  if (a < -180.0) a += 360.0;
  return a;
}

Instance random_instance(Stream& rng, const NewInstanceRange& range, int shape_count, double x0, double y0, double x1,
                         double y1) {
  Instance in;
  in.x = rng.uniform(x0, x1);
  in.y = rng.uniform(y0, y1);
  in.scale = rng.uniform(range.scale_min, range.scale_max);
  in.rotation = {rng.uniform(-range.tilt_max, range.tilt_max), rng.uniform(-range.tilt_max, range.tilt_max),
                 rng.uniform(-180.0, 180.0)};
  in.shape = static_cast<int>(rng.below(static_cast<std::uint32_t>(std::max(1, shape_count))));
  return in;
}

void perturb_instance(Instance& in, Stream& rng, const Perturbation& p, double width, double height) {
  if (!(p.probability >= 1.0 || rng.uniform() < p.probability)) return;
  in.x = std::clamp(in.x + p.offset_sigma * rng.normal(), 0.0, width);
  in.y = std::clamp(in.y + p.offset_sigma * rng.normal(), 0.0, height);
  in.rotation[2] = wrap_degrees(in.rotation[2] + p.rotation_sigma * rng.normal());
  if (p.tilt_max > 0.0) {
    in.rotation[0] = std::clamp(in.rotation[0] + p.tilt_sigma * rng.normal(), -p.tilt_max, p.tilt_max);
    in.rotation[1] = std::clamp(in.rotation[1] + p.tilt_sigma * rng.normal(), -p.tilt_max, p.tilt_max);
  }
}

Pattern random_start(const Pattern& frame, int count, const NewInstanceRange& range, int shape_count,
                     std::uint64_t seed) {
  Pattern p = frame;
  p.instances.clear();
  Stream rng(seed, 0, 0, Purpose::InitialPattern);
  for (int i = 0; i < count; ++i)
    p.instances.push_back(random_instance(rng, range, shape_count, 0.0, 0.0, frame.width, frame.height));
  if (p.has_ids)
    for (int i = 0; i < count; ++i) p.instances[static_cast<std::size_t>(i)].id = static_cast<std::uint64_t>(i);
  return p;
}

}  // namespace lp
