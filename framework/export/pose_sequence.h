#pragma once
// Where an exported animation's poses come from. The exporter asks for every frame once, in
// order 0, 1, ..., frames() - 1: lightplan's motion integrates oscillators through time and has
// no random access, so a source may keep state between calls.
//
// framework/animate's Motion plugs in as
//   struct MotionPoses : PoseSequence { Motion motion; ...; void pose(long long, Pattern& out) override
//                                       { motion.next(out); } };
// (frame 0 of Motion is the base pattern itself.)
#include <memory>

#include "framework/pattern/pattern.h"

namespace lp {

class PoseSequence {
 public:
  virtual ~PoseSequence() = default;
  virtual long long frames() const = 0;
  virtual double fps() const = 0;
  // Writes frame `frame`'s pose into `out`: the same instances, in the same order, moved.
  virtual void pose(long long frame, Pattern& out) = 0;
};

// A deterministic test motion with a closed form, for checking DCC pipelines against known
// values: instance i at time t = frame / fps, phase a = 2 pi f t + 0.7 i, moves by
//   x += amplitude sin(a), y += 0.5 amplitude cos(a)                       (pixels)
//   rotation += (10 sin(a), 10 cos(a), 30 sin(a))                           (degrees)
//   scale *= 1 + 0.1 sin(a)
// Frame 0 is not the base pattern (the phases differ per instance), unlike Motion's.
class SineMotion final : public PoseSequence {
 public:
  SineMotion(Pattern base, long long frames, double fps, double amplitude_px = 4.0, double frequency_hz = 0.5);
  long long frames() const override { return frames_; }
  double fps() const override { return fps_; }
  void pose(long long frame, Pattern& out) override;

 private:
  Pattern base_;
  long long frames_;
  double fps_, amplitude_, frequency_;
};

}  // namespace lp
