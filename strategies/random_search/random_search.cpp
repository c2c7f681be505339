// random_search: the paper's "straightforward stochastic optimization" baseline (Ji et al.,
// Section 4.1: "randomly adjusting the transformations of every instance and randomly adding or
// deleting instances"), with none of the cell heuristics.
//
// {"type": "random_search", ...} in the config's "strategy" block. Every option, its default and
// its meaning (sizes in render pixels, angles in degrees):
//
//   candidates            12     K, candidates per iteration (as the cell heuristic)
//   initial_count         20     instances of the random starting pattern
//   max_instances         5000   no creation beyond this many instances
//   scale_min, scale_max  8, 40  range of a new instance's scale, and the clamp for all scales
//   scale_step            0.1    every instance's scale is multiplied by 1 + scale_step x U[-1, 1)
//                                (the cell heuristic picks the sign from the cell; this cannot)
//   offset_sigma          1.0    per-candidate perturbation of every centre (normal, pixels)
//   rotation_sigma        3.0    ... of every rotation about z (normal, degrees)
//   tilt_sigma            1.0    ... of every rotation about x and y (normal, degrees)
//   tilt_max              30     rotations about x and y stay within [-tilt_max, tilt_max]
//   perturb_probability   1.0    chance that an instance is perturbed in a candidate
//   delete_probability    0.01   chance that a candidate drops each instance
//   create_rate           1.0    expected new instances per candidate, placed uniformly over
//                                the frame: floor(rate) of them, plus one with probability
//                                rate - floor(rate)
//
// Acceptance is the paper's: the best candidate replaces the reference if strictly better.
// Candidate k of iteration i draws every number from Stream(seed, i, k, Purpose::Propose).
#include "strategies/random_search/random_search.h"

#include <algorithm>
#include <cmath>

#include "strategies/common/options.h"

namespace lp {

RandomSearch::Options RandomSearch::Options::from_json(const Json& block, const std::string& source,
                                                       const std::string& pointer) {
  ObjectReader r(block, source, pointer);
  r.allow({"type"});
  Options o;
  o.candidates = read_int_in(r, "candidates", o.candidates, 1, 4096);
  o.MoveOptions::read(r);
  o.delete_probability = r.number("delete_probability", o.delete_probability);
  o.create_rate = r.number("create_rate", o.create_rate);
  r.finish();
  o.validate(source, pointer);
  return o;
}

void RandomSearch::Options::validate(const std::string& source, const std::string& pointer) const {
  auto bad = [&](const char* key, double v, const std::string& what) { fail_option(source, pointer, key, v, what); };
  if (candidates < 1) bad("candidates", candidates, "must be >= 1");
  MoveOptions::validate(source, pointer);
  if (!(delete_probability >= 0.0 && delete_probability <= 1.0))
    bad("delete_probability", delete_probability, "must be in [0, 1]");
  if (!(create_rate >= 0.0 && create_rate <= 1000.0)) bad("create_rate", create_rate, "must be in [0, 1000]");
}

RandomProposer::RandomProposer(const RandomSearch::Options& options, int shape_count, std::uint64_t seed)
    : o_(options), range_(options.range()), perturbation_(options.perturbation()), shape_count_(shape_count), seed_(seed) {}

void RandomProposer::propose(const Pattern& reference, std::int64_t iteration, int k, ChangeSet& out) const {
  Stream rng(seed_, static_cast<std::uint64_t>(iteration), static_cast<std::uint64_t>(k), Purpose::Propose);
  const double w = reference.width, h = reference.height;
  const std::size_t n = reference.instances.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (o_.delete_probability > 0.0 && rng.uniform() < o_.delete_probability) {
      out.removed.push_back(static_cast<std::int32_t>(i));
      continue;
    }
    const Instance& ref = reference.instances[i];
    Instance in = ref;
    in.scale = std::clamp(in.scale * (1.0 + o_.scale_step * (2.0 * rng.uniform() - 1.0)), o_.scale_min, o_.scale_max);
    perturb_instance(in, rng, perturbation_, w, h);
    if (in != ref) out.replaced.emplace_back(static_cast<std::int32_t>(i), in);
  }
  const double whole = std::floor(o_.create_rate);
  int creations = static_cast<int>(whole);
  if (o_.create_rate > whole && rng.uniform() < o_.create_rate - whole) ++creations;
  std::size_t count = n - out.removed.size();
  for (int c = 0; c < creations && count < static_cast<std::size_t>(o_.max_instances); ++c, ++count)
    out.added.push_back(random_instance(rng, range_, shape_count_, 0.0, 0.0, w, h));
}

RunSummary RandomSearch::run(const Problem& problem, Pattern& inout, const Budget& budget, const Observers& observers) {
  const int shape_count = static_cast<int>(problem.shapes.size());
  if (inout.instances.empty()) inout = random_start(inout, options_.initial_count, options_.range(), shape_count, problem.seed);
  RandomProposer proposer(options_, shape_count, problem.seed);
  LoopSettings settings{name(), options_.candidates, problem.seed};
  return run_stochastic_loop(problem.objective, proposer, settings, inout, budget, observers);
}

}  // namespace lp
