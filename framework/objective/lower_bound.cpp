#include "framework/objective/lower_bound.h"

#include <algorithm>

namespace lp {

double z_lower_bound(const Image& guide) {
  if (guide.data.empty()) return 0.0;
  double sum = 0.0;
  for (float g : guide.data) sum += std::min<double>(g, 1.0 - g);
  return sum / static_cast<double>(guide.data.size());
}

}  // namespace lp
