#include "strategies/common/random_proposer.h"

#include <algorithm>
#include <cmath>

#include "strategies/common/options.h"

namespace lp {

RandomSearchOptions RandomSearchOptions::from_json(const Json& block, const std::string& source,
                                                   const std::string& pointer) {
  ObjectReader r(block, source, pointer);
  r.allow({"type"});
  RandomSearchOptions o;
  o.candidates = read_int_in(r, "candidates", o.candidates, 1, 4096);
  o.MoveOptions::read(r);
  o.delete_probability = r.number("delete_probability", o.delete_probability);
  o.create_rate = r.number("create_rate", o.create_rate);
  r.finish();
  o.validate(source, pointer);
  return o;
}

void RandomSearchOptions::validate(const std::string& source, const std::string& pointer) const {
  auto bad = [&](const char* key, double v, const std::string& what) { fail_option(source, pointer, key, v, what); };
  if (candidates < 1) bad("candidates", candidates, "must be >= 1");
  MoveOptions::validate(source, pointer);
  if (!(delete_probability >= 0.0 && delete_probability <= 1.0))
    bad("delete_probability", delete_probability, "must be in [0, 1]");
  if (!(create_rate >= 0.0 && create_rate <= 1000.0)) bad("create_rate", create_rate, "must be in [0, 1000]");
}

RandomProposer::RandomProposer(const RandomSearchOptions& options, int shape_count, std::uint64_t seed)
    : o_(options), range_(options.range()), perturbation_(options.perturbation()), shape_count_(shape_count), seed_(seed) {}

void RandomProposer::propose(const Pattern& reference, std::int64_t iteration, int k, Pattern& out) const {
  Stream rng(seed_, static_cast<std::uint64_t>(iteration), static_cast<std::uint64_t>(k), Purpose::Propose);
  out.instances.clear();
  const double w = reference.width, h = reference.height;
  for (const Instance& ref : reference.instances) {
    if (o_.delete_probability > 0.0 && rng.uniform() < o_.delete_probability) continue;
    Instance in = ref;
    in.scale = std::clamp(in.scale * (1.0 + o_.scale_step * (2.0 * rng.uniform() - 1.0)), o_.scale_min, o_.scale_max);
    perturb_instance(in, rng, perturbation_, w, h);
    out.instances.push_back(in);
  }
  const double whole = std::floor(o_.create_rate);
  int creations = static_cast<int>(whole);
  if (o_.create_rate > whole && rng.uniform() < o_.create_rate - whole) ++creations;
  for (int c = 0; c < creations && out.instances.size() < static_cast<std::size_t>(o_.max_instances); ++c)
    out.instances.push_back(random_instance(rng, range_, shape_count_, 0.0, 0.0, w, h));
}

}  // namespace lp
