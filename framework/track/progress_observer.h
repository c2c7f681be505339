#pragma once
// The progress line: on a terminal one line rewritten in place a few times a second; otherwise
// (a log, a pipe) a plain line every few seconds. Every line shows z over the objective's quality
// reference, by its label (z_LB: a proven bound; z_ht: density's best halftone), where it has one;
// the last says why the run ended.
#include <chrono>
#include <cstdio>

#include "framework/optimize/budget.h"
#include "framework/optimize/observer.h"

namespace lp {

class ProgressObserver final : public Observer {
 public:
  ProgressObserver(std::FILE* out, bool terminal, const Budget& budget, double plain_every_s = 5.0);
  void begin(const RunInfo& info, const Pattern& initial) override;
  Action on_iteration(const IterationRecord& record, const Pattern& reference) override;
  void end(const RunSummary& summary, const Pattern& best) override;
  // The seconds finding the quality reference took before the run clock started: the first line
  // says them where the reference was searched (not a proven bound) and it took 0.05 s or more.
  void set_reference_seconds(double seconds) { reference_seconds_ = seconds; }

 private:
  void print(std::int64_t iterations, double z, std::int64_t instances, double accept_percent, double eval_rate,
             double wall_s, const char* tail);

  std::FILE* out_;
  bool terminal_;
  Budget budget_;
  double every_s_;
  double last_print_s_ = 0.0;
  std::int64_t last_iteration_ = 0, last_evaluations_ = 0, window_accepted_ = 0;
  QualityReference reference_;  // value NaN: the objective has none
  double reference_seconds_ = 0.0;
};

}  // namespace lp
