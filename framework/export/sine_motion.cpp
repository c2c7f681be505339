#include <cmath>
#include <numbers>

#include "framework/export/pose_sequence.h"

namespace lp {

SineMotion::SineMotion(Pattern base, long long frames, double fps, double amplitude_px, double frequency_hz)
    : base_(std::move(base)), frames_(frames), fps_(fps), amplitude_(amplitude_px), frequency_(frequency_hz) {}

void SineMotion::pose(long long frame, Pattern& out) {
  out.width = base_.width;
  out.height = base_.height;
  if (out.shapes != base_.shapes) out.shapes = base_.shapes;
  out.instances.resize(base_.instances.size());
  const double t = static_cast<double>(frame) / fps_;
  for (std::size_t i = 0; i < base_.instances.size(); ++i) {
    const Instance& b = base_.instances[i];
    Instance& o = out.instances[i];
    const double a = 2.0 * std::numbers::pi * frequency_ * t + 0.7 * static_cast<double>(i);
    const double s = std::sin(a), c = std::cos(a);
    o = b;
    o.x = b.x + amplitude_ * s;
    o.y = b.y + 0.5 * amplitude_ * c;
    o.rotation = {b.rotation[0] + 10.0 * s, b.rotation[1] + 10.0 * c, b.rotation[2] + 30.0 * s};
    o.scale = b.scale * (1.0 + 0.1 * s);
  }
}

}  // namespace lp
