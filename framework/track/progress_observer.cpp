#include "framework/track/progress_observer.h"

#include <algorithm>
#include <limits>
#include <string>

namespace lp {

ProgressObserver::ProgressObserver(std::FILE* out, bool terminal, const Budget& budget, double plain_every_s)
    : out_(out), terminal_(terminal), budget_(budget), every_s_(terminal ? 0.2 : plain_every_s) {}

void ProgressObserver::begin(const RunInfo& info, const Pattern&) {
  last_print_s_ = 0.0;
  last_iteration_ = 0;
  last_evaluations_ = 1;
  window_accepted_ = 0;
  z_lower_bound_ = info.z_lower_bound;
  if (!terminal_)
    std::fprintf(out_, "optimizing: %s, K = %d, seed %llu, z = %.6f with %lld instances, z_LB = %.6f\n",
                 info.strategy.c_str(), info.candidates, static_cast<unsigned long long>(info.seed), info.z_initial,
                 static_cast<long long>(info.instances_initial), info.z_lower_bound);
}

Action ProgressObserver::on_iteration(const IterationRecord& r, const Pattern&) {
  window_accepted_ += r.accepted;
  const double window = r.wall_s - last_print_s_;
  if (window < every_s_) return Action::Continue;
  const std::int64_t iterations = r.iteration + 1;
  const double accept = 100.0 * window_accepted_ / std::max<std::int64_t>(1, iterations - last_iteration_);
  const double eval_rate = (r.evaluations - last_evaluations_) / std::max(window, 1e-9);
  const double iter_rate = (iterations - last_iteration_) / std::max(window, 1e-9);
  double left = std::numeric_limits<double>::infinity();
  if (budget_.max_seconds > 0) left = std::min(left, budget_.max_seconds - r.wall_s);
  if (budget_.max_iterations > 0 && iter_rate > 0) left = std::min(left, (budget_.max_iterations - iterations) / iter_rate);
  if (budget_.max_evaluations > 0 && eval_rate > 0) left = std::min(left, (budget_.max_evaluations - r.evaluations) / eval_rate);
  char when[32];
  if (left == std::numeric_limits<double>::infinity()) std::snprintf(when, sizeof when, "no limit");
  else std::snprintf(when, sizeof when, "%.0f s left", std::max(0.0, left));
  char ratio[32] = "";
  if (z_lower_bound_ > 0.0) std::snprintf(ratio, sizeof ratio, " (%.3f z_LB)", r.z_reference / z_lower_bound_);
  std::fprintf(out_, "%siteration %lld  z %.6f%s  instances %d  accepted %.0f%%  %.0f eval/s  %.0f s  %s%s",
               terminal_ ? "\r" : "", static_cast<long long>(iterations), r.z_reference, ratio, r.instances, accept,
               eval_rate, r.wall_s, when, terminal_ ? "\x1b[K" : "\n");
  std::fflush(out_);
  printed_ = true;
  last_print_s_ = r.wall_s;
  last_iteration_ = iterations;
  last_evaluations_ = r.evaluations;
  window_accepted_ = 0;
  return Action::Continue;
}

// The summary line itself is the command's to print (on stdout, with the output paths).
void ProgressObserver::end(const RunSummary&, const Pattern&) {
  if (terminal_ && printed_) std::fputc('\n', out_);
  std::fflush(out_);
}

}  // namespace lp
