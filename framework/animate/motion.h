#pragma once
// Stage 2 of the paper's animation: instances grouped by fuzzy C-means, each group swaying on
// two oscillators (the major one along the wind), each instance on five more of its own (three
// rotations, two planar offsets), the instance's motion added to its group's, both clamped.
//
// Everything random is drawn once in the constructor; next() then costs O(instances) and keeps
// only oscillator states, so memory does not grow with the frame count. Frames come in order:
// the oscillators integrate through time, there is no random access.
#include <array>
#include <cstdint>
#include <vector>

#include "framework/animate/animation_options.h"
#include "framework/animate/oscillator.h"
#include "framework/pattern/pattern.h"

namespace lp {

struct InstanceOffset {
  double dx = 0.0, dy = 0.0;           // pixels, after clamping
  std::array<double, 3> rotation{};    // degrees, after clamping
};

class Motion {
 public:
  Motion(const Pattern& base, const AnimationOptions& options);

  // Writes the pose of frame frame() into `out` (the base pattern moved), then advances.
  // Frame 0 is the base pattern itself: every oscillator starts at rest.
  void next(Pattern& out);
  long long frame() const { return frame_; }

  int groups() const { return static_cast<int>(group_offset_.size()); }
  const std::vector<int>& group_of() const { return group_of_; }
  // The offsets of the pose next() last wrote.
  const std::array<double, 2>& group_offset(int g) const { return group_offset_[g]; }
  const InstanceOffset& instance_offset(std::size_t i) const { return instance_offset_[i]; }

 private:
  enum { kGroupAxes = 2, kInstanceAxes = 5 };
  struct Signal {
    std::uint32_t index;  // into the signal table of its kind
    std::uint32_t shift;  // time shift, frames (non-zero only for pooled signals)
  };
  float sample(const std::vector<float>& table, int axes, int axis, Signal s, long long t) const;
  void compute_offsets();
  void step_oscillators();

  Pattern base_;
  AnimationOptions o_;
  int n_ = 0;
  double cos_wind_ = 1.0, sin_wind_ = 0.0;
  std::vector<int> group_of_;
  std::vector<float> group_signal_;     // groups x 2 x N, excitations in [-1, 1]
  std::vector<float> instance_signal_;  // pool x 5 x N
  std::vector<Signal> instance_source_;
  std::array<double, kGroupAxes> group_gain_{};        // w^2 * magnitude: force per unit excitation
  std::array<double, kInstanceAxes> instance_gain_{};
  std::vector<Oscillator> group_osc_;     // groups x 2
  std::vector<Oscillator> instance_osc_;  // instances x 5
  std::vector<std::array<double, 2>> group_offset_;
  std::vector<InstanceOffset> instance_offset_;
  long long frame_ = 0;
};

}  // namespace lp
