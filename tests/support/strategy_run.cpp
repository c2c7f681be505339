#include "tests/support/strategy_run.h"

#include <cmath>
#include <cstring>

#include <tbb/global_control.h>

#include "framework/objective/mean_abs_difference.h"
#include "tests/support/random_pattern.h"

namespace lp::test {

Image soft_guide(int w, int h, double centre_x, double sigma) {
  Image g(w, h, 1);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const double dx = x - centre_x * w, dy = y - 0.5 * h;
      g.at(x, y) = static_cast<float>(std::exp(-(dx * dx + dy * dy) / (2 * sigma * w * sigma * w)));
    }
  return g;
}

Pattern empty_frame(int w, int h) {
  Pattern p;
  p.width = w;
  p.height = h;
  p.shapes = {"builtin:triangle", "builtin:square", "builtin:circle"};
  return p;
}

Action RunLog::on_iteration(const IterationRecord& r, const Pattern&) {
  z_reference.push_back(r.z_reference);
  z_all.insert(z_all.end(), r.z_candidates.begin(), r.z_candidates.end());
  columns.insert(columns.end(), r.columns.begin(), r.columns.end());
  accepted.push_back(r.accepted);
  stages.push_back(r.stage);
  iterations.push_back(r.iteration);
  return Action::Continue;
}

StrategyRun run_strategy(Strategy& strategy, const Image& guide, int threads, std::int64_t iterations,
                         std::uint64_t seed) {
  tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
  Budget b;
  b.max_iterations = iterations;
  return run_strategy(strategy, guide, b, seed);
}

StrategyRun run_strategy(Strategy& strategy, const Image& guide, const Budget& budget, std::uint64_t seed,
                         const Observers& extra) {
  const ShapeSet shapes = builtin_shapes();
  MeanAbsDifference objective(guide, shapes);
  StrategyRun out;
  out.pattern = empty_frame(guide.width, guide.height);
  Observers observers{&out.log};
  observers.insert(observers.end(), extra.begin(), extra.end());
  out.summary = strategy.run(Problem{objective, guide, shapes, seed}, out.pattern, budget, observers);
  return out;
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

bool same_pattern(const Pattern& a, const Pattern& b) {
  if (a.instances.size() != b.instances.size()) return false;
  for (std::size_t i = 0; i < a.instances.size(); ++i) {
    const Instance &p = a.instances[i], &q = b.instances[i];
    if (std::memcmp(&p.x, &q.x, sizeof p.x) || std::memcmp(&p.y, &q.y, sizeof p.y) ||
        std::memcmp(&p.scale, &q.scale, sizeof p.scale) || p.rotation != q.rotation || p.shape != q.shape)
      return false;
  }
  return true;
}

}  // namespace lp::test
