// The progress line (framework/track/progress_observer.cpp): the first line names the guide's
// z_LB, every line shows z / z_LB, the last one why the run ended; and through a real pipeline
// (which every config's strategy is), whose first line once read "z_LB = nan".
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>

#include "framework/track/progress_observer.h"
#include "strategies/registry.h"
#include "tests/support/strategy_run.h"

namespace lp {
namespace {

// What a ProgressObserver writes, as a string.
struct Captured {
  char* data = nullptr;
  std::size_t size = 0;
  std::FILE* file = open_memstream(&data, &size);
  ~Captured() {
    if (file) std::fclose(file);
    std::free(data);
  }
  std::string text() {
    std::fflush(file);
    return std::string(data, size);
  }
};

IterationRecord at(std::int64_t iteration, double wall_s, double z) {
  IterationRecord r;
  r.iteration = iteration;
  r.evaluations = 1 + 4 * (iteration + 1);
  r.z_reference = z;
  r.wall_s = wall_s;
  r.instances = 7;
  return r;
}

TEST(ProgressLine, ShowsTheLowerBoundFirstAndTheRatioOnEveryLine) {
  Captured out;
  ProgressObserver p(out.file, false, Budget{.max_seconds = 60, .converge = true}, 5.0);
  p.begin(RunInfo{"local_search", 4, 1, 0.5, 0, {0.25}}, Pattern{});
  p.on_iteration(at(0, 1.0, 0.45), Pattern{});  // within the 5 s between plain lines: not printed
  p.on_iteration(at(9, 6.0, 0.375), Pattern{});
  RunSummary s;
  s.reason = StopReason::Stalled;
  s.iterations = 20;
  s.evaluations = 81;
  s.accepted = 5;
  s.z_final = 0.3;
  s.wall_s = 8.0;
  s.instances = 9;
  p.end(s, Pattern{});
  EXPECT_EQ(
      out.text(),
      "optimizing: local_search, K = 4, seed 1, z = 0.500000 (2.000 z_LB) with 0 instances, z_LB = 0.250000\n"
      "iteration 10  z 0.375000 (1.500 z_LB)  instances 7  accepted 0%  7 eval/s  6 s  54 s left at most\n"
      "iteration 20  z 0.300000 (1.200 z_LB)  instances 9  accepted 25%  10 eval/s  8 s  converged (no improvement)\n");
}

TEST(ProgressLine, SaysWhenThereIsNoBoundOrItIsZero) {
  Captured none, zero;
  ProgressObserver a(none.file, false, Budget{.converge = true}, 5.0),
      b(zero.file, false, Budget{.max_iterations = 100}, 5.0);
  a.begin(RunInfo{"x", 1, 1, 0.5, 0, {}}, Pattern{});  // reference NaN: the objective has none
  a.on_iteration(at(0, 5.0, 0.4), Pattern{});
  b.begin(RunInfo{"x", 1, 1, 0.5, 0, {.value = 0.0}}, Pattern{});
  b.on_iteration(at(0, 5.0, 0.4), Pattern{});
  EXPECT_NE(none.text().find("with 0 instances, z_LB unknown\niteration 1  z 0.400000  instances 7"), std::string::npos)
      << none.text();
  EXPECT_NE(none.text().find("  no limit\n"), std::string::npos) << none.text();  // nothing to be "at most"
  EXPECT_NE(
      zero.text().find("z = 0.500000 (z_LB 0) with 0 instances, z_LB = 0.000000\niteration 1  z 0.400000 (z_LB 0)"),
      std::string::npos)
      << zero.text();
}

TEST(ProgressLine, NamesAHalftoneReferenceByItsLabelAndSaysItIsNoBound) {
  Captured out;
  ProgressObserver p(out.file, false, Budget{.max_iterations = 100}, 5.0);
  p.begin(RunInfo{"x", 1, 1, 0.5, 0, QualityReference{0.25, "z_ht", false, "reached, not a bound"}}, Pattern{});
  p.on_iteration(at(0, 5.0, 0.2), Pattern{});
  EXPECT_NE(out.text().find("z = 0.500000 (2.000 z_ht) with 0 instances, z_ht = 0.250000 (reached, not a bound)\n"
                            "iteration 1  z 0.200000 (0.800 z_ht)"),
            std::string::npos)
      << out.text();
}

// The halftone is searched before the run clock starts: the first line says how long that took,
// where it took long enough to notice, so a run's wall time beyond its cap reads as what it is.
TEST(ProgressLine, SaysHowLongASearchedReferenceTookBeforeTheRunClock) {
  const QualityReference ht{0.25, "z_ht", false, "reached, not a bound"}, lb{0.25, "z_LB", true, ""};
  auto first_line = [](const QualityReference& ref, double seconds) {
    Captured out;
    ProgressObserver p(out.file, false, Budget{.max_iterations = 100}, 5.0);
    p.set_reference_seconds(seconds);
    p.begin(RunInfo{"x", 1, 1, 0.5, 0, ref}, Pattern{});
    return out.text();
  };
  EXPECT_NE(first_line(ht, 0.72).find("z_ht = 0.250000 (reached, not a bound; found in 0.7 s, before the run clock)\n"),
            std::string::npos)
      << first_line(ht, 0.72);
  EXPECT_NE(first_line(ht, 0.01).find("z_ht = 0.250000 (reached, not a bound)\n"), std::string::npos);
  EXPECT_NE(first_line(lb, 0.72).find("z_LB = 0.250000\n"), std::string::npos);  // a bound is not searched
}

// in_motion's z_est: the line says what the value is, with the proven bound beside it.
TEST(ProgressLine, AnEstimateSaysSoAndNamesTheProvenBound) {
  Captured out;
  ProgressObserver p(out.file, false, Budget{.max_iterations = 100}, 5.0);
  p.begin(RunInfo{"x", 1, 1, 0.5, 0,
                  QualityReference{0.25, "z_est", false, "an estimate, not a bound; proven: z_LB = 0.125000"}},
          Pattern{});
  EXPECT_NE(out.text().find("z_est = 0.250000 (an estimate, not a bound; proven: z_LB = 0.125000)\n"),
            std::string::npos)
      << out.text();
}

TEST(ProgressLine, APipelinesFirstLineNamesTheGuidesBound) {
  // A uniform 0.2 guide (13107 of the objective's 65535 guide units, exactly): z_LB =
  // mean(min(G, 1 - G)) = 0.2, and the empty start's z is 0.2.
  auto pipeline = make_pipeline(Json::parse(R"({"type": "local_search", "candidates": 4})"), "t.json", "/strategy");
  Captured out;
  ProgressObserver p(out.file, false, Budget{.max_iterations = 3}, 5.0);
  test::run_strategy(*pipeline, Image(32, 32, 1, 0.2f), Budget{.max_iterations = 3}, 1, {&p});
  const std::string text = out.text();
  EXPECT_EQ(
      text.rfind(
          "optimizing: local_search, K = 4, seed 1, z = 0.200000 (1.000 z_LB) with 0 instances, z_LB = 0.200000\n", 0),
      0u)
      << text;
  EXPECT_EQ(text.find("nan"), std::string::npos) << text;
  EXPECT_NE(text.find("iteration limit\n"), std::string::npos) << text;
}

}  // namespace
}  // namespace lp
