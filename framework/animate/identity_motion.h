#pragma once
// The looping motion of a pattern that moves by identity (motion.h, "Which motion a file gets")
// as tables, so that any one instance can be posed at any frame from itself alone: its pose at
// frame t is a function of its id, its centre and t. That is what an objective of the moving
// pattern needs (in_motion_objective.h: a one-instance change is posed in each sampled frame
// without the others) and what Motion plays, so both give the same bits.
//
// Each oscillator is linear and time-invariant and runs in its periodic steady state, so its
// response to a signal shifted by h frames is its response shifted by h: one walk over the period
// per signal (pool entry and axis) gives every owner of that signal, and the clamped offsets of
// every frame are stored (as floats). The pool entry and shift of an owner are drawn exactly as Motion drew
// them before the tables, so an id keeps its signals. Memory: table_bytes().
#include <array>
#include <cstdint>
#include <vector>

#include "framework/animate/animation_options.h"
#include "framework/pattern/pattern.h"

namespace lp {

struct InstanceOffset {
  double dx = 0.0, dy = 0.0;         // pixels, after clamping
  std::array<double, 3> rotation{};  // degrees, after clamping
};

// Where an instance's motion comes from: its group and its signals' pool entry and time shift.
struct MotionKey {
  int group = 0;
  std::uint32_t entry = 0;
  std::uint32_t shift = 0;
};

class IdentityMotion {
 public:
  // A looping motion (options.loop) over `period` frames for `groups` (at least one centre).
  // `entries`: the pool entries to tabulate, ascending (null: every entry, to pose any id).
  IdentityMotion(const MotionGroups& groups, const AnimationOptions& options, long long period,
                 const std::vector<std::uint32_t>* entries = nullptr);
  // The tables' bytes for every entry, before any is made (for the memory budget).
  static std::uint64_t table_bytes(std::size_t groups, const AnimationOptions& options, long long period);

  // The pool entries the instances of `p` draw their signals from, ascending and distinct.
  static std::vector<std::uint32_t> entries_in_use(const Pattern& p, const AnimationOptions& options, long long period);

  long long period() const { return n_; }
  int groups() const { return static_cast<int>(groups_.centres.size()); }
  // The pool entry an id's signals come from.
  std::uint32_t entry_of(std::uint64_t id) const;
  // The instance's group (drawn from its membership of the centres at its own centre), entry and shift.
  MotionKey key(const Instance& in) const;
  // What an id alone decides of its key: the uniform its group is drawn with, its entry and shift.
  // key() is these with group_at() of the centre; a caller that keys one id at many centres (a
  // move scored again and again) keeps them.
  struct IdDraws {
    double group_draw = 0.0;
    std::uint32_t entry = 0, shift = 0;
  };
  IdDraws id_draws(std::uint64_t id) const;
  // The group drawn with `u` from the memberships of the centres at (x, y).
  int group_at(double x, double y, double u) const;

  std::array<double, 2> group_offset(int group, long long t) const;
  InstanceOffset instance_offset(const MotionKey& key, long long t) const;
  // `base` moved to its pose at frame t (0 <= t < period); `out` may be `base`'s copy.
  void pose(const Instance& base, const MotionKey& key, long long t, Instance& out) const;
  // Where a key's offsets are in the tables, found once to pose its instance in many frames.
  struct StoredOffset {
    float dx, dy, rotation[3];
  };
  struct Rows {
    const std::array<float, 2>* group;  // the group's row, one entry per frame
    const StoredOffset* instance;       // the signals' row
    std::size_t shift;
  };
  Rows rows(const MotionKey& key) const;
  // pose(), where `out` holds `base`'s other fields already: writes only what the motion moves
  // (centre and rotation), so a change posed frame after frame is copied once, not once a frame.
  void pose_moved_fields(const Instance& base, const Rows& rows, long long t, Instance& out) const;
  // The pieces of pose_moved_fields(): the signals' offset at frame t, and the pose from both offsets
  // (in_motion keeps each instance's offsets at its sampled frames, not to read the tables in a move).
  const StoredOffset& offset_at(const Rows& rows, long long t) const;
  static void pose_from(const Instance& base, const std::array<float, 2>& group, const StoredOffset& offset,
                        Instance& out);
  // Values held in the tables (tests of their size).
  std::size_t table_values() const { return group_table_.size() * 2 + instance_table_.size() * 5; }

 private:
  MotionGroups groups_;
  AnimationOptions o_;
  long long n_ = 0;
  std::uint32_t group_pool_ = 1, instance_pool_ = 1;
  std::vector<std::uint32_t> slot_of_entry_;  // instance pool entry -> table slot (UINT32_MAX: not made)
  // Stored as floats (a millionth of a pixel or degree), so the tables hold what the excitation
  // tables did: 2 and 5 floats per owner and frame.
  std::vector<std::array<float, 2>> group_table_;  // group x period
  std::vector<StoredOffset> instance_table_;       // slot x period
};

}  // namespace lp
