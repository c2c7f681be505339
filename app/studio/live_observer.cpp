#include "app/studio/live_observer.h"

namespace lp::studio {

void LiveObserver::add(const CurvePoint& p) {
  job_.last = p;
  // The starting pattern's row (iteration -1, one per layer) always stays: the descent is
  // measured from it, and -1 % stride is never 0.
  auto kept_at = [this](const CurvePoint& q) { return q.iteration < 0 || q.iteration % job_.stride == 0; };
  if (!kept_at(p)) return;
  if (job_.curve.size() >= kMaxCurve) {
    std::size_t kept = 0;
    job_.stride *= 2;
    for (const CurvePoint& q : job_.curve)
      if (kept_at(q)) job_.curve[kept++] = q;
    job_.curve.resize(kept);
    if (!kept_at(p)) return;
  }
  job_.curve.push_back(p);
}

void LiveObserver::begin(const RunInfo& info, const Pattern& initial) {
  std::lock_guard lock(job_.mutex);
  CurvePoint p;
  p.iteration = -1;  // the starting pattern, before iteration 0
  p.evaluations = 1;
  p.z_reference = p.z_min = p.z_max = info.z_initial;
  p.instances = static_cast<std::int32_t>(info.instances_initial);
  p.layer = layer_;
  add(p);
  job_.reference = initial;
  ++job_.reference_version;
}

Action LiveObserver::on_iteration(const IterationRecord& r, const Pattern& reference) {
  {
    std::lock_guard lock(job_.mutex);
    add(CurvePoint{r.iteration, r.evaluations, r.z_reference, r.z_min, r.z_max, r.wall_s, r.instances, layer_});
    if (r.wall_s - rate_s_ >= 0.5) {
      if (rate_s_ > 0.0)
        job_.evals_per_s = static_cast<double>(r.evaluations - rate_evaluations_) / (r.wall_s - rate_s_);
      rate_s_ = r.wall_s;
      rate_evaluations_ = r.evaluations;
    }
    if (r.wall_s - last_copy_s_ >= 0.1) {
      last_copy_s_ = r.wall_s;
      job_.reference = reference;
      ++job_.reference_version;
    }
  }
  job_.gate.wait();
  return Action::Continue;
}

void LiveObserver::end(const RunSummary&, const Pattern& best) {
  std::lock_guard lock(job_.mutex);
  job_.reference = best;
  ++job_.reference_version;
}

}  // namespace lp::studio
