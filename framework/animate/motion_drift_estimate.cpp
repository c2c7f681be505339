#include "framework/animate/motion_drift_estimate.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace lp {

namespace {

// The best one still pixel can do against the target values it is seen at.
double still_pixel_cost(double crisp_sum, double crisp_count, std::vector<double>& blurred, double unit) {
  double c = std::min(crisp_sum, crisp_count * unit - crisp_sum);
  if (!blurred.empty()) {
    auto mid = blurred.begin() + static_cast<std::ptrdiff_t>(blurred.size() / 2);
    std::nth_element(blurred.begin(), mid, blurred.end());
    const double median = *mid;
    for (double v : blurred) c += std::fabs(v - median);
  }
  return c;
}

}  // namespace

double motion_drift_cost(const DriftTarget& target, const std::function<int(int, int)>& group_of,
                         const std::vector<std::vector<std::array<int, 2>>>& shifts) {
  const int w = target.width, h = target.height;
  if (w <= 0 || h <= 0 || !target.values || target.values->size() < static_cast<std::size_t>(w) * h || shifts.empty())
    throw std::invalid_argument("motion_drift_cost: a target of at least width x height values and at least one group");
  const std::size_t frames = shifts.front().size();
  int m = 0;  // the still pixels seen lie within the largest shift of the frame
  for (const auto& g : shifts) {
    if (g.size() != frames || frames == 0)
      throw std::invalid_argument("motion_drift_cost: every group needs the same frames");
    for (const auto& s : g) m = std::max({m, std::abs(s[0]), std::abs(s[1])});
  }
  const int ew = w + 2 * m, eh = h + 2 * m;
  const std::size_t pixels = static_cast<std::size_t>(w) * h;
  // Bucket every (p, k) by the still pixel q it shows, counting sort over q.
  std::vector<std::uint32_t> seen_at(pixels * frames);
  std::vector<std::uint32_t> start(static_cast<std::size_t>(ew) * eh + 1, 0);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const int g = group_of(x, y);
      if (g < 0 || static_cast<std::size_t>(g) >= shifts.size())
        throw std::invalid_argument("motion_drift_cost: a group past the shifts");
      for (std::size_t k = 0; k < frames; ++k) {
        const auto& s = shifts[static_cast<std::size_t>(g)][k];
        const std::size_t q = static_cast<std::size_t>(y - s[1] + m) * ew + static_cast<std::size_t>(x - s[0] + m);
        seen_at[(static_cast<std::size_t>(y) * w + x) * frames + k] = static_cast<std::uint32_t>(q);
        ++start[q + 1];
      }
    }
  for (std::size_t q = 1; q < start.size(); ++q) start[q] += start[q - 1];
  std::vector<std::uint32_t> fill(start.begin(), start.end() - 1), pixel_of(pixels * frames);
  for (std::size_t i = 0; i < seen_at.size(); ++i)
    pixel_of[fill[seen_at[i]]++] = static_cast<std::uint32_t>(i / frames);

  const std::vector<std::int32_t>& values = *target.values;
  std::vector<double> blurred;
  double total = 0.0;
  for (std::size_t q = 0; q + 1 < start.size(); ++q) {
    double crisp_sum = 0.0, crisp_count = 0.0;
    blurred.clear();
    for (std::uint32_t j = start[q]; j < start[q + 1]; ++j) {
      const std::uint32_t p = pixel_of[j];
      if (!target.binary || (*target.binary)[p]) {
        crisp_sum += values[p];
        crisp_count += 1.0;
      } else {
        blurred.push_back(values[p]);
      }
    }
    total += still_pixel_cost(crisp_sum, crisp_count, blurred, target.unit);
  }
  return total / (static_cast<double>(frames) * static_cast<double>(pixels) * target.unit);
}

}  // namespace lp
