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
    : o_(options), range_(options.range()), perturbation_(options.perturbation()), shape_count_(shape_count),
      seed_(seed) {}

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

}  // namespace lp
