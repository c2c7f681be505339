#include "strategies/common/random_proposer.h"

#include <algorithm>
#include <cmath>

#include "framework/core/option_reader.h"

namespace lp {

RandomSearchOptions RandomSearchOptions::from_json(const Json& block, const std::string& source,
                                                   const std::string& pointer) {
  auto o = read_options<RandomSearchOptions>(block, source, pointer, {"type"});
  o.validate(source, pointer);
  return o;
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
