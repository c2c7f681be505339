#pragma once
// Stage 2 of the paper's animation: instances grouped by fuzzy C-means, each group swaying on
// two oscillators (the major one along the wind), each instance on five more of its own (three
// rotations, two planar offsets), the instance's motion added to its group's, both clamped.
//
// Everything random is drawn once in the constructor; next() then costs O(instances) and keeps
// only oscillator states, so memory does not grow with the frame count. Frames come in order:
// the oscillators integrate through time, there is no random access.
//
// With options.loop (the default) the motion is periodic over `frames`: every excitation has that
// period and every oscillator starts in its periodic steady state (periodic.h), so frame `frames`
// would be frame 0 again and a sequence of `frames` frames plays as a seamless loop. The clamps
// act on the displayed offsets, not on the oscillators, so they keep the period. Without loop,
// the excitations are options.samples long (repeated past that) and every oscillator starts at
// rest: frame 0 is the base pattern itself.
//
// Which motion (docs/animation.md, "Which motion a file gets"): a pattern with stored groups and
// instance ids (has_identity_motion) moves by identity: an instance's excitations, time shift and
// group draw are keyed by its id, its group drawn from its membership of the stored centres at its
// own centre, and the signal pool's size does not depend on the instance count, so adding or
// deleting one instance leaves every other instance's pose bit-identical. Any other pattern moves
// as version 1 did: keyed by index, groups by fuzzy C-means of all the centres. A looping identity
// motion plays IdentityMotion's tables (identity_motion.h), which pose any instance at any frame
// alone: what the in_motion objective scores is what this plays, bit for bit.
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "framework/animate/animation_options.h"
#include "framework/animate/identity_motion.h"
#include "framework/animate/oscillator.h"
#include "framework/pattern/pattern.h"

namespace lp {

class Motion {
 public:
  // `frames` is the sequence's length, which a looping motion needs (std::invalid_argument if it
  // is not in [1, kMaxLoopFrames]); a motion that does not loop ignores it.
  Motion(const Pattern& base, const AnimationOptions& options, long long frames = 0);

  // Writes the pose of frame frame() into `out` (the base pattern moved), then advances.
  void next(Pattern& out);
  long long frame() const { return frame_; }
  // Frames after which the motion repeats: the sequence's length, or options.samples.
  long long period() const { return n_; }

  int groups() const { return static_cast<int>(group_offset_.size()); }
  const std::vector<int>& group_of() const { return group_of_; }
  // The offsets of the pose next() last wrote.
  const std::array<double, 2>& group_offset(int g) const { return group_offset_[g]; }
  const InstanceOffset& instance_offset(std::size_t i) const { return instance_offset_[i]; }
  // Values in the excitation or offset tables (tests of the pool's memory).
  std::size_t signal_floats() const {
    return tables_ ? tables_->table_values() : group_.signal.size() + instance_.signal.size();
  }
  // Every oscillator's (displacement, velocity) now, groups' first (tests of the period); empty
  // for a motion played from tables.
  std::vector<std::array<double, 2>> oscillator_states() const;

 private:
  struct Signal {
    std::uint32_t index;  // into the signal table of its kind
    std::uint32_t shift;  // time shift, frames (non-zero only for pooled signals)
  };
  // The oscillators of one kind (groups: 2 axes, instances: 5), driven from a table of `pool`
  // excitations; owners beyond the pool share one at their own time shift.
  struct Kind {
    int axes = 0;
    std::vector<float> signal;     // pool x axes x period, excitations in [-1, 1]
    std::vector<Signal> source;    // per owner
    std::array<double, 5> gain{};  // w^2 * magnitude per axis: force per unit excitation
    OscillatorCoefficients coefficients{};
    std::vector<Oscillator> osc;  // owners x axes
    double force(int axis, Signal s, long long t, long long period) const;
  };
  int assign_groups(const Pattern& base);  // returns the group count
  // `keys`: each owner's id (identity motion), or null: the owners' indices (version 1).
  void make_signals(Kind& kind, std::size_t owners, std::size_t pool_limit, std::uint64_t kind_id, double beta,
                    const std::vector<std::uint64_t>* keys = nullptr);
  void start(Kind& kind) const;
  void compute_offsets();
  void step_oscillators();

  void next_from_tables(Pattern& out);

  Pattern base_;
  AnimationOptions o_;
  std::unique_ptr<IdentityMotion> tables_;  // a looping identity motion
  std::vector<MotionKey> keys_;             // per instance, with tables_
  long long n_ = 0;
  double cos_wind_ = 1.0, sin_wind_ = 0.0;
  std::vector<int> group_of_;
  Kind group_, instance_;
  std::vector<std::array<double, 2>> group_offset_;
  std::vector<InstanceOffset> instance_offset_;
  long long frame_ = 0;
};

}  // namespace lp
