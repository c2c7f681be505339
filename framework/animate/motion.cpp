#include "framework/animate/motion.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "framework/animate/excitation.h"
#include "framework/animate/fuzzy_cmeans.h"
#include "framework/core/rng.h"

namespace lp {

namespace {

enum : std::uint64_t { kGroupKind = 0, kInstanceKind = 1 };

double omega2(double hz) {
  const double w = 2.0 * std::numbers::pi * hz;
  return w * w;
}

void clamp_length(double& x, double& y, double limit) {
  const double len = std::hypot(x, y);
  if (len > limit) {
    const double s = len > 0.0 ? limit / len : 0.0;
    x *= s;
    y *= s;
  }
}

}  // namespace

Motion::Motion(const Pattern& base, const AnimationOptions& o) : base_(base), o_(o), n_(o.samples) {
  const std::size_t count = base.instances.size();
  const double wind = o.wind_angle * std::numbers::pi / 180.0;
  cos_wind_ = std::cos(wind);
  sin_wind_ = std::sin(wind);

  // Groups: fuzzy C-means on the centres, then a uniform draw against each row's running sum.
  int group_count = 1;
  group_of_.assign(count, 0);
  if (count > 0) {
    std::vector<std::array<double, 2>> centres(count);
    for (std::size_t i = 0; i < count; ++i) centres[i] = {base.instances[i].x, base.instances[i].y};
    FuzzyCMeansOptions fo;
    fo.clusters = o.group_count(count);
    fo.fuzzifier = o.fuzzifier;
    fo.tolerance = 1e-5;
    fo.max_iterations = 200;
    fo.seed = o.seed;
    const FuzzyCMeansResult fcm = fuzzy_cmeans(centres, fo);
    group_count = fcm.clusters;
    for (std::size_t i = 0; i < count; ++i) {
      Stream draw(o.seed, i, 0, Purpose::Groups, 1);
      group_of_[i] = draw_group(fcm, i, draw.uniform());
    }
  }

  // Excitations, each from its own stream keyed by (owner, axis, kind), so adding an instance
  // leaves every other instance's motion unchanged.
  ExcitationGenerator gen(n_);
  auto fill = [&](std::vector<float>& table, std::size_t owners, int axes, std::uint64_t kind, double beta) {
    table.resize(owners * axes * static_cast<std::size_t>(n_));
    ExcitationSpec spec{n_, o.fps, beta, o.deviation};
    for (std::size_t w = 0; w < owners; ++w)
      for (int a = 0; a < axes; ++a) {
        Stream s(o.seed, w, static_cast<std::uint64_t>(a), Purpose::Animate, kind);
        const auto e = gen.generate(spec, s);
        std::copy(e.begin(), e.end(), table.begin() + static_cast<std::ptrdiff_t>((w * axes + a) * n_));
      }
  };
  fill(group_signal_, static_cast<std::size_t>(group_count), kGroupAxes, kGroupKind, o.group.oscillator.beta);
  const std::size_t pool = std::min<std::size_t>(count, static_cast<std::size_t>(o.signal_pool));
  fill(instance_signal_, pool, kInstanceAxes, kInstanceKind, o.instance.oscillator.beta);
  instance_source_.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    if (i < pool) {
      instance_source_[i] = {static_cast<std::uint32_t>(i), 0};
    } else {
      // A looped 1/f^beta signal shifted in time keeps its amplitude spectrum: a fresh-looking
      // excitation without the memory of a new one.
      Stream s(o.seed, i, 0, Purpose::Animate, 2);
      instance_source_[i] = {s.below(static_cast<std::uint32_t>(pool)), s.below(static_cast<std::uint32_t>(n_))};
    }
  }

  const double gk = omega2(o.group.oscillator.frequency), ik = omega2(o.instance.oscillator.frequency);
  group_gain_ = {gk * o.group.major, gk * o.group.minor};
  instance_gain_ = {ik * o.instance.offset, ik * o.instance.offset, ik * o.instance.rotation[0],
                    ik * o.instance.rotation[1], ik * o.instance.rotation[2]};
  const double dt = 1.0 / o.fps;
  const auto gc = oscillator_coefficients(o.group.oscillator.frequency, o.group.oscillator.damping, dt);
  const auto ic = oscillator_coefficients(o.instance.oscillator.frequency, o.instance.oscillator.damping, dt);
  group_osc_.reserve(static_cast<std::size_t>(group_count) * kGroupAxes);
  for (int g = 0; g < group_count; ++g)
    for (int a = 0; a < kGroupAxes; ++a)
      group_osc_.emplace_back(gc, group_gain_[a] * sample(group_signal_, kGroupAxes, a, {static_cast<std::uint32_t>(g), 0}, 0));
  instance_osc_.reserve(count * kInstanceAxes);
  for (std::size_t i = 0; i < count; ++i)
    for (int a = 0; a < kInstanceAxes; ++a)
      instance_osc_.emplace_back(ic, instance_gain_[a] * sample(instance_signal_, kInstanceAxes, a, instance_source_[i], 0));
  group_offset_.assign(static_cast<std::size_t>(group_count), {0.0, 0.0});
  instance_offset_.assign(count, {});
}

float Motion::sample(const std::vector<float>& table, int axes, int axis, Signal s, long long t) const {
  const long long k = (t + s.shift) % n_;  // loops: the inverse FFT's output is periodic in N
  return table[(static_cast<std::size_t>(s.index) * axes + axis) * n_ + static_cast<std::size_t>(k)];
}

void Motion::compute_offsets() {
  for (std::size_t g = 0; g < group_offset_.size(); ++g) {
    const double along = group_osc_[g * kGroupAxes].displacement();
    const double across = group_osc_[g * kGroupAxes + 1].displacement();
    double dx = along * cos_wind_ - across * sin_wind_;
    double dy = along * sin_wind_ + across * cos_wind_;
    clamp_length(dx, dy, o_.group.range);
    group_offset_[g] = {dx, dy};
  }
  for (std::size_t i = 0; i < instance_offset_.size(); ++i) {
    const Oscillator* osc = &instance_osc_[i * kInstanceAxes];
    InstanceOffset& off = instance_offset_[i];
    off.dx = osc[0].displacement();
    off.dy = osc[1].displacement();
    clamp_length(off.dx, off.dy, o_.instance.offset_range);
    for (int k = 0; k < 3; ++k) {
      const double lim = o_.instance.rotation_range[k];
      off.rotation[k] = std::clamp(osc[2 + k].displacement(), -lim, lim);
    }
  }
}

void Motion::step_oscillators() {
  const long long t = frame_ + 1;
  for (std::size_t g = 0; g < group_offset_.size(); ++g)
    for (int a = 0; a < kGroupAxes; ++a)
      group_osc_[g * kGroupAxes + a].step(group_gain_[a] *
                                          sample(group_signal_, kGroupAxes, a, {static_cast<std::uint32_t>(g), 0}, t));
  for (std::size_t i = 0; i < instance_offset_.size(); ++i)
    for (int a = 0; a < kInstanceAxes; ++a)
      instance_osc_[i * kInstanceAxes + a].step(instance_gain_[a] *
                                                sample(instance_signal_, kInstanceAxes, a, instance_source_[i], t));
}

void Motion::next(Pattern& out) {
  compute_offsets();
  if (out.instances.size() != base_.instances.size() || out.width != base_.width || out.shapes != base_.shapes) out = base_;
  for (std::size_t i = 0; i < base_.instances.size(); ++i) {
    const Instance& b = base_.instances[i];
    Instance& p = out.instances[i];
    const auto& g = group_offset_[static_cast<std::size_t>(group_of_[i])];
    const InstanceOffset& off = instance_offset_[i];
    p = b;
    p.x = b.x + g[0] + off.dx;
    p.y = b.y + g[1] + off.dy;
    for (int k = 0; k < 3; ++k) p.rotation[k] = b.rotation[k] + off.rotation[k];
  }
  step_oscillators();
  ++frame_;
}

}  // namespace lp
