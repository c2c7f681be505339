#include "framework/animate/guide_groups.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "framework/animate/fuzzy_cmeans.h"
#include "framework/core/rng.h"

namespace lp {

namespace {

using Point = std::array<double, 2>;

struct Weighted {
  std::vector<Point> at;
  std::vector<double> w;
  double total = 0.0;
};

// Block sums of G over stride x stride blocks, each at its block's centre: the light, not a
// point sample of it, so a thin stroke between grid points still counts.
Weighted light_blocks(const Image& g) {
  int stride = 1;
  auto blocks = [&](int s) {
    return static_cast<std::size_t>((g.width + s - 1) / s) * static_cast<std::size_t>((g.height + s - 1) / s);
  };
  while (blocks(stride) > kGuideGroupPoints) stride *= 2;
  Weighted out;
  for (int by = 0; by < g.height; by += stride)
    for (int bx = 0; bx < g.width; bx += stride) {
      const int x1 = std::min(g.width, bx + stride), y1 = std::min(g.height, by + stride);
      double sum = 0.0;
      for (int y = by; y < y1; ++y)
        for (int x = bx; x < x1; ++x) sum += std::max(0.0f, g.at(x, y, 0));
      if (!(sum > 0.0)) continue;
      out.at.push_back({0.5 * (bx + x1), 0.5 * (by + y1)});
      out.w.push_back(sum);
      out.total += sum;
    }
  return out;
}

// Draws index i with probability weight[i] / sum (the last positive one if rounding runs past).
std::size_t weighted_pick(const std::vector<double>& weight, Stream& rng) {
  double total = 0.0;
  for (double v : weight) total += v;
  const double target = rng.uniform() * total;
  double acc = 0.0;
  std::size_t last = 0;
  for (std::size_t i = 0; i < weight.size(); ++i) {
    if (weight[i] <= 0.0) continue;
    last = i;
    acc += weight[i];
    if (acc > target) return i;
  }
  return last;
}

// k-means++ with every draw weighted by the light as well: spread-out centres where it is.
std::vector<Point> seed_centres(const Weighted& pts, int c, std::uint64_t seed) {
  Stream rng(seed, 0, 0, Purpose::Groups, 3);
  std::vector<Point> centres = {pts.at[weighted_pick(pts.w, rng)]};
  std::vector<double> d(pts.at.size(), std::numeric_limits<double>::infinity()), weight(pts.at.size());
  while (static_cast<int>(centres.size()) < c) {
    double total = 0.0;
    for (std::size_t i = 0; i < pts.at.size(); ++i) {
      const double dx = pts.at[i][0] - centres.back()[0], dy = pts.at[i][1] - centres.back()[1];
      d[i] = std::min(d[i], dx * dx + dy * dy);
      weight[i] = pts.w[i] * d[i];
      total += weight[i];
    }
    if (total <= 0.0) break;  // fewer distinct blocks than groups
    centres.push_back(pts.at[weighted_pick(weight, rng)]);
  }
  return centres;
}

}  // namespace

MotionGroups guide_groups(const Image& guide, const AnimationOptions& o) {
  MotionGroups out;
  out.fuzzifier = o.fuzzifier;
  const Weighted pts = light_blocks(guide);
  if (pts.at.empty()) {
    out.centres = {{0.5 * guide.width, 0.5 * guide.height}};
    return out;
  }
  const int wanted = o.groups > 0
                         ? o.groups
                         : std::max(1, static_cast<int>(std::lround(std::sqrt(pts.total / kLightPerGroupUnit / 4.0))));
  out.centres = seed_centres(pts, std::min<int>(wanted, static_cast<int>(pts.at.size())), o.seed);
  const std::size_t c = out.centres.size();
  std::vector<double> row, sums(3 * c);
  for (int iteration = 0; iteration < 200; ++iteration) {
    std::fill(sums.begin(), sums.end(), 0.0);
    for (std::size_t i = 0; i < pts.at.size(); ++i) {
      fcm_memberships(pts.at[i], out.centres, o.fuzzifier, row);
      for (std::size_t j = 0; j < c; ++j) {
        const double um = pts.w[i] * (o.fuzzifier == 2.0 ? row[j] * row[j] : std::pow(row[j], o.fuzzifier));
        sums[3 * j] += um * pts.at[i][0];
        sums[3 * j + 1] += um * pts.at[i][1];
        sums[3 * j + 2] += um;
      }
    }
    double moved = 0.0;
    for (std::size_t j = 0; j < c; ++j) {
      if (!(sums[3 * j + 2] > 0.0)) continue;
      const Point next = {sums[3 * j] / sums[3 * j + 2], sums[3 * j + 1] / sums[3 * j + 2]};
      moved = std::max({moved, std::abs(next[0] - out.centres[j][0]), std::abs(next[1] - out.centres[j][1])});
      out.centres[j] = next;
    }
    if (moved < 1e-3) break;  // pixels: far below anything a group's sway could show
  }
  return out;
}

}  // namespace lp
