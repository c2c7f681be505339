#include "framework/track/progress_observer.h"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <string>

#include "framework/track/quality_text.h"

namespace lp {

ProgressObserver::ProgressObserver(std::FILE* out, bool terminal, const Budget& budget, double plain_every_s)
    : out_(out), terminal_(terminal), budget_(budget), every_s_(terminal ? 0.2 : plain_every_s) {}

void ProgressObserver::begin(const RunInfo& info, const Pattern&) {
  last_print_s_ = 0.0;
  last_iteration_ = 0;
  last_evaluations_ = 1;
  window_accepted_ = 0;
  reference_ = info.reference;
  const QualityReference& ref = info.reference;
  // A value the search reached, not a bound, says so: z below it is possible. An objective
  // without one says so here, once, and the later lines show no ratio.
  char found[64] = "";
  if (!ref.proven && reference_seconds_ >= 0.05)
    std::snprintf(found, sizeof found, "; found in %.1f s, before the run clock", reference_seconds_);
  if (!terminal_)
    std::fprintf(out_, "optimizing: %s, K = %d, seed %llu, z = %.6f%s with %lld instances, %s\n", info.strategy.c_str(),
                 info.candidates, static_cast<unsigned long long>(info.seed), info.z_initial,
                 reference_ratio(info.z_initial, ref).c_str(), static_cast<long long>(info.instances_initial),
                 reference_statement(ref, found).c_str());
}

void ProgressObserver::print(std::int64_t iterations, double z, std::int64_t instances, double accept_percent,
                             double eval_rate, double wall_s, const char* tail) {
  std::fprintf(out_, "%siteration %lld  z %.6f%s  instances %lld  accepted %.0f%%  %.0f eval/s  %.0f s  %s%s",
               terminal_ ? "\r" : "", static_cast<long long>(iterations), z, reference_ratio(z, reference_).c_str(),
               static_cast<long long>(instances), accept_percent, eval_rate, wall_s, tail, terminal_ ? "\x1b[K" : "\n");
  std::fflush(out_);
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
  if (budget_.max_iterations > 0 && iter_rate > 0)
    left = std::min(left, (budget_.max_iterations - iterations) / iter_rate);
  if (budget_.max_evaluations > 0 && eval_rate > 0)
    left = std::min(left, (budget_.max_evaluations - r.evaluations) / eval_rate);
  char when[48];
  // "At most" where the convergence rule may end the run sooner.
  if (left == std::numeric_limits<double>::infinity()) std::snprintf(when, sizeof when, "no limit");
  else
    std::snprintf(when, sizeof when, "%.0f s left%s", std::max(0.0, left),
                  budget_.converge_applies() ? " at most" : "");
  print(iterations, r.z_reference, r.instances, accept, eval_rate, r.wall_s, when);
  last_print_s_ = r.wall_s;
  last_iteration_ = iterations;
  last_evaluations_ = r.evaluations;
  window_accepted_ = 0;
  return Action::Continue;
}

// The last line says why the run ended ("converged ..."), in place of the time left; the summary
// line itself is the command's to print (on stdout, with the output paths).
void ProgressObserver::end(const RunSummary& s, const Pattern&) {
  const double accept = 100.0 * s.accepted / std::max<std::int64_t>(1, s.iterations);
  print(s.iterations, s.z_final, s.instances, accept, s.evaluations / std::max(s.wall_s, 1e-9), s.wall_s,
        stop_reason_name(s.reason));
  if (terminal_) std::fputc('\n', out_);
  std::fflush(out_);
}

}  // namespace lp
