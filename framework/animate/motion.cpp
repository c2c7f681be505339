#include "framework/animate/motion.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#include <stdexcept>

#include "framework/animate/excitation.h"
#include "framework/animate/fuzzy_cmeans.h"
#include "framework/animate/motion_detail.h"
#include "framework/animate/periodic.h"
#include "framework/core/rng.h"

namespace lp {

using namespace motion_detail;

Motion::Motion(const Pattern& base, const AnimationOptions& o, long long frames) : base_(base), o_(o) {
  if (o.loop && (frames < 1 || frames > kMaxLoopFrames))
    throw std::invalid_argument("Motion: a looping motion needs the sequence's length, 1 to " +
                                std::to_string(kMaxLoopFrames));
  n_ = o.loop ? frames : o.samples;
  const std::size_t count = base.instances.size();
  if (o.loop && has_identity_motion(base)) {
    // Only the pool entries some instance uses are tabulated.
    const std::vector<std::uint32_t> entries = IdentityMotion::entries_in_use(base, o, n_);
    tables_ = std::make_unique<IdentityMotion>(base.groups, o, n_, &entries);
    keys_.resize(count);
    group_of_.resize(count);
    for (std::size_t i = 0; i < count; ++i) {
      keys_[i] = tables_->key(base.instances[i]);
      group_of_[i] = keys_[i].group;
    }
    group_offset_.assign(static_cast<std::size_t>(tables_->groups()), {0.0, 0.0});
    instance_offset_.assign(count, {});
    return;
  }
  const double wind = o.wind_angle * std::numbers::pi / 180.0;
  cos_wind_ = std::cos(wind);
  sin_wind_ = std::sin(wind);

  const int group_count = assign_groups(base);
  std::vector<std::uint64_t> ids;
  if (has_identity_motion(base))
    for (const Instance& in : base.instances) ids.push_back(in.id);

  group_.axes = 2;
  instance_.axes = 5;
  make_signals(group_, static_cast<std::size_t>(group_count), static_cast<std::size_t>(group_count), kGroupKind,
               o.group.oscillator.beta);
  make_signals(instance_, count, static_cast<std::size_t>(o.signal_pool), kInstanceKind, o.instance.oscillator.beta,
               ids.empty() ? nullptr : &ids);

  const double gk = omega2(o.group.oscillator.frequency), ik = omega2(o.instance.oscillator.frequency);
  group_.gain = {gk * o.group.major, gk * o.group.minor, 0.0, 0.0, 0.0};
  instance_.gain = {ik * o.instance.offset, ik * o.instance.offset, ik * o.instance.rotation[0],
                    ik * o.instance.rotation[1], ik * o.instance.rotation[2]};
  const double dt = 1.0 / o.fps;
  group_.coefficients = oscillator_coefficients(o.group.oscillator.frequency, o.group.oscillator.damping, dt);
  instance_.coefficients = oscillator_coefficients(o.instance.oscillator.frequency, o.instance.oscillator.damping, dt);
  start(group_);
  start(instance_);
  group_offset_.assign(static_cast<std::size_t>(group_count), {0.0, 0.0});
  instance_offset_.assign(count, {});
}

int Motion::assign_groups(const Pattern& base) {
  const std::size_t count = base.instances.size();
  group_of_.assign(count, 0);
  if (has_identity_motion(base)) {
    // Stored centres: an instance's group depends on its own centre and id alone.
    const MotionGroups& g = base.groups;
    std::vector<double> row;
    for (std::size_t i = 0; i < count; ++i) {
      const Instance& in = base.instances[i];
      fcm_memberships({in.x, in.y}, g.centres, g.fuzzifier, row);
      Stream draw(o_.seed, in.id, 0, Purpose::Groups, 1);
      group_of_[i] = draw_group(row.data(), static_cast<int>(row.size()), draw.uniform());
    }
    return static_cast<int>(g.centres.size());
  }
  // Version 1: fuzzy C-means on the centres, then a uniform draw against each row's running sum.
  if (count == 0) return 1;
  std::vector<std::array<double, 2>> centres(count);
  for (std::size_t i = 0; i < count; ++i) centres[i] = {base.instances[i].x, base.instances[i].y};
  FuzzyCMeansOptions fo;
  fo.clusters = o_.group_count(count);
  fo.fuzzifier = o_.fuzzifier;
  fo.tolerance = 1e-5;
  fo.max_iterations = 200;
  fo.seed = o_.seed;
  const FuzzyCMeansResult fcm = fuzzy_cmeans(centres, fo);
  for (std::size_t i = 0; i < count; ++i) {
    Stream draw(o_.seed, i, 0, Purpose::Groups, 1);
    group_of_[i] = draw_group(fcm, i, draw.uniform());
  }
  return fcm.clusters;
}

// Each excitation from its own stream keyed by (pool entry, axis, kind), an owner's entry and
// time shift by its key, so adding an owner leaves every other owner's motion unchanged. Keyed by
// id the pool's size is the limit alone (not the count), and only the entries some owner uses are
// made, in ascending order: memory min(owners, pool) x axes x period floats.
void Motion::make_signals(Kind& kind, std::size_t owners, std::size_t pool_limit, std::uint64_t kind_id, double beta,
                          const std::vector<std::uint64_t>* keys) {
  const auto n = static_cast<std::size_t>(n_);
  const std::size_t affordable = affordable_pool(kind.axes, n_);
  const std::size_t pool = keys ? std::min(pool_limit, affordable) : std::min({owners, pool_limit, affordable});
  const std::uint64_t shift_id = kind_id == kInstanceKind ? kInstanceShift : kGroupShift;
  std::vector<Signal> wanted(owners);  // index: the pool entry
  for (std::size_t i = 0; i < owners; ++i) {
    const std::uint64_t key = keys ? (*keys)[i] : i;
    if (key < pool) {
      wanted[i] = {static_cast<std::uint32_t>(key), 0};
    } else {
      // A periodic 1/f^beta signal shifted in time keeps its amplitude spectrum and its period:
      // a fresh-looking excitation without the memory of a new one.
      Stream s(o_.seed, key, 0, Purpose::Animate, shift_id);
      wanted[i] = {s.below(static_cast<std::uint32_t>(pool)), s.below(static_cast<std::uint32_t>(n_))};
    }
  }
  std::vector<std::uint32_t> entries(owners);
  for (std::size_t i = 0; i < owners; ++i) entries[i] = wanted[i].index;
  std::sort(entries.begin(), entries.end());
  entries.erase(std::unique(entries.begin(), entries.end()), entries.end());
  kind.signal.resize(entries.size() * kind.axes * n);
  ExcitationGenerator gen(static_cast<int>(n_));
  const ExcitationSpec spec{static_cast<int>(n_), o_.fps, beta, o_.deviation};
  for (std::size_t w = 0; w < entries.size(); ++w)
    for (int a = 0; a < kind.axes; ++a) {
      Stream s(o_.seed, entries[w], static_cast<std::uint64_t>(a), Purpose::Animate, kind_id);
      const auto e = gen.generate(spec, s);
      std::copy(e.begin(), e.end(), kind.signal.begin() + static_cast<std::ptrdiff_t>((w * kind.axes + a) * n));
    }
  kind.source.resize(owners);
  for (std::size_t i = 0; i < owners; ++i) {
    const auto slot = std::lower_bound(entries.begin(), entries.end(), wanted[i].index) - entries.begin();
    kind.source[i] = {static_cast<std::uint32_t>(slot), wanted[i].shift};
  }
}

double Motion::Kind::force(int axis, Signal s, long long t, long long period) const {
  const long long k = (t + s.shift) % period;  // the inverse FFT's output is periodic in its length
  return gain[axis] * signal[(static_cast<std::size_t>(s.index) * axes + axis) * period + static_cast<std::size_t>(k)];
}

void Motion::start(Kind& kind) const {
  const std::size_t owners = kind.source.size();
  kind.osc.assign(owners * kind.axes, Oscillator{});
  if (!o_.loop) {
    for (std::size_t i = 0; i < owners; ++i)
      for (int a = 0; a < kind.axes; ++a)
        kind.osc[i * kind.axes + a] = Oscillator(kind.coefficients, kind.force(a, kind.source[i], 0, n_));
    return;
  }
  // An owner at shift h of a pooled signal starts where that signal's periodic solution is at
  // step h (the system is time-invariant), so each pooled signal's solution is walked once, its
  // owners taken in order of shift.
  std::vector<std::size_t> order(owners);
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
    const Signal a = kind.source[x], b = kind.source[y];
    return a.index != b.index ? a.index < b.index : a.shift < b.shift;
  });
  const Eigen::Matrix2d a_pow_n = step_matrix_power(kind.coefficients, n_);
  std::vector<double> p(static_cast<std::size_t>(n_));
  for (std::size_t first = 0; first < owners;) {
    const std::uint32_t j = kind.source[order[first]].index;
    std::size_t last = first;
    while (last < owners && kind.source[order[last]].index == j) ++last;
    for (int a = 0; a < kind.axes; ++a) {
      for (long long t = 0; t < n_; ++t) p[static_cast<std::size_t>(t)] = kind.force(a, {j, 0}, t, n_);
      const OscillatorState s0 = periodic_start(kind.coefficients, a_pow_n, p);
      Oscillator walk(kind.coefficients, p[0], s0.u, s0.v);
      long long t = 0;
      for (std::size_t k = first; k < last; ++k) {
        const std::size_t owner = order[k];
        for (; t < kind.source[owner].shift; ++t) walk.step(p[static_cast<std::size_t>((t + 1) % n_)]);
        kind.osc[owner * kind.axes + a] = walk;
      }
    }
    first = last;
  }
}

std::vector<std::array<double, 2>> Motion::oscillator_states() const {
  std::vector<std::array<double, 2>> out;
  for (const Kind* k : {&group_, &instance_})
    for (const Oscillator& o : k->osc) out.push_back({o.displacement(), o.velocity()});
  return out;
}

void Motion::compute_offsets() {
  for (std::size_t g = 0; g < group_offset_.size(); ++g) {
    const double along = group_.osc[g * 2].displacement();
    const double across = group_.osc[g * 2 + 1].displacement();
    double dx = along * cos_wind_ - across * sin_wind_;
    double dy = along * sin_wind_ + across * cos_wind_;
    clamp_length(dx, dy, o_.group.range);
    group_offset_[g] = {dx, dy};
  }
  for (std::size_t i = 0; i < instance_offset_.size(); ++i) {
    const Oscillator* osc = &instance_.osc[i * 5];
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
  for (Kind* kind : {&group_, &instance_})
    for (std::size_t i = 0; i < kind->source.size(); ++i)
      for (int a = 0; a < kind->axes; ++a) kind->osc[i * kind->axes + a].step(kind->force(a, kind->source[i], t, n_));
}

void Motion::next_from_tables(Pattern& out) {
  if (out.instances.size() != base_.instances.size() || out.width != base_.width || out.shapes != base_.shapes)
    out = base_;
  const long long t = frame_ % n_;
  for (std::size_t g = 0; g < group_offset_.size(); ++g)
    group_offset_[g] = tables_->group_offset(static_cast<int>(g), t);
  for (std::size_t i = 0; i < base_.instances.size(); ++i) {
    instance_offset_[i] = tables_->instance_offset(keys_[i], t);
    tables_->pose(base_.instances[i], keys_[i], t, out.instances[i]);
  }
  ++frame_;
}

void Motion::next(Pattern& out) {
  if (tables_) return next_from_tables(out);
  compute_offsets();
  if (out.instances.size() != base_.instances.size() || out.width != base_.width || out.shapes != base_.shapes)
    out = base_;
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
