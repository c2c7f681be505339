#pragma once
// One piece of work the studio runs on its own thread: an optimization, an animation (frames,
// video, light masks, glTF) or an in-memory preview of the motion. The HTTP threads only read
// its state under its mutex; the work's thread never waits on them, except while paused.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "framework/optimize/pausable_clock.h"
#include "framework/pattern/pattern.h"
#include "framework/shape/shape.h"

namespace lp::studio {

// Holds the work's thread between two steps (iterations, frames) while paused. The step is
// not touched: a paused and resumed run computes exactly what an unpaused one does. clock()
// stands still while the thread is held, so a paused run does not spend its max_seconds
// (it is the run's Budget::clock).
class PauseGate {
 public:
  void pause();
  void resume();
  void release();  // for good: stop or shutdown
  bool paused() const;
  void wait();  // returns at once unless paused
  const RunClock& clock() const { return clock_; }

 private:
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  bool paused_ = false, released_ = false;
  PausableClock clock_;
};

// One row of the live z curve (the run file has every row; this one is thinned when long).
struct CurvePoint {
  std::int64_t iteration = 0, evaluations = 0;
  double z_reference = 0, z_min = 0, z_max = 0, wall_s = 0;
  std::int32_t instances = 0, layer = 0;
};

struct Job {
  std::string id, kind;  // kind: optimize, animate, preview
  std::string output;    // workspace-relative: the run file or the output folder
  // Every file and folder it writes, absolute (derived names included: a run's pattern, render
  // and preview); no two running jobs share one, nor a path inside another's folder.
  std::vector<std::filesystem::path> files, folders;
  std::atomic<bool> stop{false};
  PauseGate gate;

  mutable std::mutex mutex;           // guards everything below
  std::string state = "running";      // running, done, stopped, failed
  std::string message;                // the summary line or the error
  std::vector<std::string> warnings;  // what preparing and running it said (workspace-relative)
  double started_s = 0.0;
  // optimize
  std::vector<CurvePoint> curve;
  std::int64_t stride = 1;  // the curve keeps every stride-th iteration (and the last)
  CurvePoint last{-2};      // iteration -2: nothing yet (-1: the starting pattern)
  double evals_per_s = 0.0;
  std::vector<double> z_lb;             // per layer: the objective's quality reference (NaN: none)
  std::vector<std::string> z_lb_label;  // its label per layer: "z_LB", "z_ht"
  std::int32_t layer = 0, layers = 1;
  Pattern reference;                 // the current reference, copied at most every 0.1 s
  const ShapeSet* shapes = nullptr;  // the current layer's (owned by `work`)
  std::uint64_t reference_version = 0;
  // animate and preview
  long long frames_done = 0, frames_total = 0;
  std::vector<std::string> frames_png;  // preview frames, encoded
  double fps = 30.0;

  // The rendered reference, made once per version whoever asks (render_mutex serializes it).
  std::mutex render_mutex;
  std::uint64_t png_version = ~std::uint64_t{0};
  std::string png;

  std::shared_ptr<void> work;  // what the thread works on (kept until the job is dropped)
  std::thread thread;

  void finish(const std::string& state, const std::string& message);
  bool running() const;
};

}  // namespace lp::studio
