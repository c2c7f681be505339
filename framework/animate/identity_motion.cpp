#include "framework/animate/identity_motion.h"

#include <limits>
#include <stdexcept>

#include "framework/animate/excitation.h"
#include "framework/animate/fuzzy_cmeans.h"
#include "framework/animate/motion_detail.h"
#include "framework/animate/oscillator.h"
#include "framework/animate/periodic.h"
#include "framework/core/rng.h"

namespace lp {

using namespace motion_detail;

namespace {

constexpr std::uint32_t kNoSlot = std::numeric_limits<std::uint32_t>::max();

// The displacement of one oscillator over its period in the periodic steady state, driven by the
// excitation of (entry, axis, kind) times `gain`, frame t after t steps (as Motion steps it).
std::vector<double> periodic_response(ExcitationGenerator& gen, const ExcitationSpec& spec, const AnimationOptions& o,
                                      std::uint32_t entry, int axis, std::uint64_t kind, double gain,
                                      const OscillatorCoefficients& k, const Eigen::Matrix2d& a_pow_n) {
  Stream s(o.seed, entry, static_cast<std::uint64_t>(axis), Purpose::Animate, kind);
  const std::vector<double> e = gen.generate(spec, s);
  const std::size_t n = e.size();
  std::vector<double> p(n);
  for (std::size_t t = 0; t < n; ++t)
    p[t] = gain * static_cast<double>(static_cast<float>(e[t]));  // Motion keeps floats
  const OscillatorState s0 = periodic_start(k, a_pow_n, p);
  Oscillator walk(k, p[0], s0.u, s0.v);
  std::vector<double> out(n);
  for (std::size_t t = 0; t < n; ++t) {
    out[t] = walk.displacement();
    walk.step(p[(t + 1) % n]);
  }
  return out;
}

std::uint32_t instance_pool(const AnimationOptions& o, long long period) {
  return static_cast<std::uint32_t>(
      std::min<std::size_t>(static_cast<std::size_t>(o.signal_pool), affordable_pool(5, period)));
}

// An owner whose key is inside the pool has that entry; any other shares a drawn entry at a drawn
// time shift (a periodic 1/f^beta signal shifted keeps its spectrum and period).
std::pair<std::uint32_t, std::uint32_t> source_of(std::uint64_t key, std::uint32_t pool, std::uint64_t shift_kind,
                                                  std::uint64_t seed, long long period) {
  if (key < pool) return {static_cast<std::uint32_t>(key), 0};
  Stream s(seed, key, 0, Purpose::Animate, shift_kind);
  const std::uint32_t entry = s.below(pool);
  return {entry, s.below(static_cast<std::uint32_t>(period))};
}

}  // namespace

std::vector<std::uint32_t> IdentityMotion::entries_in_use(const Pattern& p, const AnimationOptions& o,
                                                          long long period) {
  const std::uint32_t pool = instance_pool(o, period);
  std::vector<std::uint32_t> e;
  for (const Instance& in : p.instances) e.push_back(source_of(in.id, pool, kInstanceShift, o.seed, period).first);
  std::sort(e.begin(), e.end());
  e.erase(std::unique(e.begin(), e.end()), e.end());
  return e;
}

std::uint64_t IdentityMotion::table_bytes(std::size_t groups, const AnimationOptions& o, long long period) {
  const std::size_t pool = instance_pool(o, period);
  return static_cast<std::uint64_t>(period) * (groups * sizeof(std::array<float, 2>) + pool * sizeof(StoredOffset));
}

IdentityMotion::IdentityMotion(const MotionGroups& groups, const AnimationOptions& o, long long period,
                               const std::vector<std::uint32_t>* entries)
    : groups_(groups), o_(o), n_(period) {
  if (!o.loop || period < 1 || period > kMaxLoopFrames || groups.empty())
    throw std::invalid_argument("IdentityMotion: a looping motion of stored groups over 1 to 1000000 frames");
  const std::size_t g = groups.centres.size();
  group_pool_ = static_cast<std::uint32_t>(std::min(g, affordable_pool(2, n_)));
  instance_pool_ = instance_pool(o, n_);
  const auto n = static_cast<std::size_t>(n_);
  ExcitationGenerator gen(static_cast<int>(n_));
  const double dt = 1.0 / o.fps;

  // Groups: the two axes along and across the wind, each group's signal at its own shift.
  {
    const ExcitationSpec spec{static_cast<int>(n_), o.fps, o.group.oscillator.beta, o.deviation};
    const auto k = oscillator_coefficients(o.group.oscillator.frequency, o.group.oscillator.damping, dt);
    const Eigen::Matrix2d an = step_matrix_power(k, n_);
    const double gain = omega2(o.group.oscillator.frequency);
    const double wind = o.wind_angle * std::numbers::pi / 180.0, c = std::cos(wind), s = std::sin(wind);
    group_table_.resize(g * n);
    std::vector<std::vector<double>> along(group_pool_), across(group_pool_);
    for (std::uint32_t e = 0; e < group_pool_; ++e) {
      along[e] = periodic_response(gen, spec, o, e, 0, kGroupKind, gain * o.group.major, k, an);
      across[e] = periodic_response(gen, spec, o, e, 1, kGroupKind, gain * o.group.minor, k, an);
    }
    for (std::size_t q = 0; q < g; ++q) {
      const auto [entry, shift] = source_of(q, group_pool_, kGroupShift, o.seed, n_);
      for (std::size_t t = 0; t < n; ++t) {
        const std::size_t at = (t + shift) % n;
        double dx = along[entry][at] * c - across[entry][at] * s;
        double dy = along[entry][at] * s + across[entry][at] * c;
        clamp_length(dx, dy, o.group.range);
        group_table_[q * n + t] = {static_cast<float>(dx), static_cast<float>(dy)};
      }
    }
  }

  // Instances: five axes per pool entry (two offsets, three rotations), clamped per frame.
  std::vector<std::uint32_t> all;
  if (!entries) {
    all.resize(instance_pool_);
    for (std::uint32_t e = 0; e < instance_pool_; ++e) all[e] = e;
    entries = &all;
  }
  slot_of_entry_.assign(instance_pool_, kNoSlot);
  instance_table_.resize(entries->size() * n);
  const ExcitationSpec spec{static_cast<int>(n_), o.fps, o.instance.oscillator.beta, o.deviation};
  const auto k = oscillator_coefficients(o.instance.oscillator.frequency, o.instance.oscillator.damping, dt);
  const Eigen::Matrix2d an = step_matrix_power(k, n_);
  const double w2 = omega2(o.instance.oscillator.frequency);
  const std::array<double, 5> gain = {w2 * o.instance.offset, w2 * o.instance.offset, w2 * o.instance.rotation[0],
                                      w2 * o.instance.rotation[1], w2 * o.instance.rotation[2]};
  for (std::size_t slot = 0; slot < entries->size(); ++slot) {
    const std::uint32_t e = (*entries)[slot];
    if (e >= instance_pool_) throw std::invalid_argument("IdentityMotion: a pool entry past the pool");
    slot_of_entry_[e] = static_cast<std::uint32_t>(slot);
    std::array<std::vector<double>, 5> d;
    for (int a = 0; a < 5; ++a) d[a] = periodic_response(gen, spec, o, e, a, kInstanceKind, gain[a], k, an);
    for (std::size_t t = 0; t < n; ++t) {
      double dx = d[0][t], dy = d[1][t];
      clamp_length(dx, dy, o.instance.offset_range);
      StoredOffset& off = instance_table_[slot * n + t];
      off.dx = static_cast<float>(dx);
      off.dy = static_cast<float>(dy);
      for (int r = 0; r < 3; ++r)
        off.rotation[r] =
            static_cast<float>(std::clamp(d[2 + r][t], -o.instance.rotation_range[r], o.instance.rotation_range[r]));
    }
  }
}

std::uint32_t IdentityMotion::entry_of(std::uint64_t id) const {
  return source_of(id, instance_pool_, kInstanceShift, o_.seed, n_).first;
}

MotionKey IdentityMotion::key(const Instance& in) const {
  const IdDraws d = id_draws(in.id);
  return {group_at(in.x, in.y, d.group_draw), d.entry, d.shift};
}

IdentityMotion::IdDraws IdentityMotion::id_draws(std::uint64_t id) const {
  Stream draw(o_.seed, id, 0, Purpose::Groups, 1);
  const auto [entry, shift] = source_of(id, instance_pool_, kInstanceShift, o_.seed, n_);
  return {draw.uniform(), entry, shift};
}

int IdentityMotion::group_at(double x, double y, double u) const {
  thread_local std::vector<double> row;
  fcm_memberships({x, y}, groups_.centres, groups_.fuzzifier, row);
  return draw_group(row.data(), static_cast<int>(row.size()), u);
}

std::array<double, 2> IdentityMotion::group_offset(int group, long long t) const {
  const auto& g =
      group_table_[static_cast<std::size_t>(group) * static_cast<std::size_t>(n_) + static_cast<std::size_t>(t)];
  return {g[0], g[1]};
}

IdentityMotion::Rows IdentityMotion::rows(const MotionKey& key) const {
  const std::uint32_t slot = slot_of_entry_[key.entry];
  if (slot == kNoSlot) throw std::logic_error("IdentityMotion: the entry of this instance was not tabulated");
  const auto n = static_cast<std::size_t>(n_);
  return {group_table_.data() + static_cast<std::size_t>(key.group) * n, instance_table_.data() + slot * n, key.shift};
}

InstanceOffset IdentityMotion::instance_offset(const MotionKey& key, long long t) const {
  const Rows r = rows(key);
  const StoredOffset& s = r.instance[(static_cast<std::size_t>(t) + r.shift) % static_cast<std::size_t>(n_)];
  return {s.dx, s.dy, {s.rotation[0], s.rotation[1], s.rotation[2]}};
}

void IdentityMotion::pose(const Instance& b, const MotionKey& key, long long t, Instance& p) const {
  p = b;
  pose_moved_fields(b, rows(key), t, p);
}

// The sums in pose()'s order (centre + group + instance), from the floats the tables store.
// t and the shift are both below the period, so their sum wraps by one subtraction: a 64-bit
// division there stood in front of the table loads (4% of in_motion's loop, perf).
void IdentityMotion::pose_moved_fields(const Instance& b, const Rows& r, long long t, Instance& p) const {
  pose_from(b, r.group[static_cast<std::size_t>(t)], offset_at(r, t), p);
}

const IdentityMotion::StoredOffset& IdentityMotion::offset_at(const Rows& r, long long t) const {
  const std::size_t n = static_cast<std::size_t>(n_), at = static_cast<std::size_t>(t) + r.shift;
  return r.instance[at >= n ? at - n : at];
}

void IdentityMotion::pose_from(const Instance& b, const std::array<float, 2>& g, const StoredOffset& s, Instance& p) {
  p.x = b.x + double{g[0]} + double{s.dx};
  p.y = b.y + double{g[1]} + double{s.dy};
  for (int k = 0; k < 3; ++k) p.rotation[k] = b.rotation[k] + double{s.rotation[k]};
}

}  // namespace lp
