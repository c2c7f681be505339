#pragma once
// The studio's view of a running optimization: each iteration adds a row to the job's live
// curve, and the reference is copied for the page at most every 0.1 s; then, while the job is
// paused, it holds the optimizer's thread here, between two iterations, so the search itself
// is untouched. No HTTP thread is woken from here: the event streams poll the job.
#include "app/studio/job.h"
#include "framework/optimize/observer.h"

namespace lp::studio {

class LiveObserver final : public Observer {
 public:
  LiveObserver(Job& job, std::int32_t layer) : job_(job), layer_(layer) {}
  void begin(const RunInfo& info, const Pattern& initial) override;
  Action on_iteration(const IterationRecord& record, const Pattern& reference) override;
  void end(const RunSummary& summary, const Pattern& best) override;

  static constexpr std::size_t kMaxCurve = 20000;  // then every other row goes and the stride doubles

 private:
  void add(const CurvePoint& p);  // job_.mutex held
  Job& job_;
  std::int32_t layer_;
  double last_copy_s_ = -1e300;
  double rate_s_ = 0.0;
  std::int64_t rate_evaluations_ = 0;
};

}  // namespace lp::studio
