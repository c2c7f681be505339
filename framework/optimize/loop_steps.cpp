#include "framework/optimize/loop_steps.h"

#include <algorithm>
#include <numeric>

namespace lp {

Choice choose_best(const std::vector<double>& z) {
  Choice c{0, z.empty() ? 0.0 : z[0]};
  for (int k = 0; k < static_cast<int>(z.size()); ++k) {
    if (z[k] < z[c.pick]) c.pick = k;
    if (z[k] > c.z_max) c.z_max = z[k];
  }
  return c;
}

std::vector<int> disjoint_improvements(const CandidateSlots& c, int pick, double z_reference, std::size_t instances,
                                       std::int64_t max_instances) {
  std::vector<int> taken = {pick};
  std::vector<int> order(static_cast<std::size_t>(c.size()));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return c.z[a] < c.z[b]; });
  const auto growth = [&](int k) {
    return static_cast<std::int64_t>(c.changes[k].added.size()) -
           static_cast<std::int64_t>(c.changes[k].removed.size());
  };
  std::int64_t count = static_cast<std::int64_t>(instances) + growth(pick);
  for (int k : order) {
    if (!(c.z[k] < z_reference)) break;
    if (k == pick || c.whole[k]) continue;
    const std::int64_t grows = growth(k);
    if (max_instances > 0 && grows > 0 && count + grows > max_instances) continue;
    const bool clash = std::any_of(taken.begin(), taken.end(), [&](int t) {
      return c.touched[t].intersects(c.touched[k]) || share_instances(c.changes[t], c.changes[k]);
    });
    if (clash) continue;
    taken.push_back(k);
    count += grows;
  }
  return taken;
}

}  // namespace lp
