#include "framework/animate/fuzzy_cmeans.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "framework/core/rng.h"

namespace lp {

namespace {

double dist2(const std::array<double, 2>& a, const std::array<double, 2>& b) {
  const double dx = a[0] - b[0], dy = a[1] - b[1];
  return dx * dx + dy * dy;
}

// k-means++ seeding: spread-out starting centres make the fixed point found independent of luck
// for well-separated data, and the draws come from the run's own stream.
std::vector<std::array<double, 2>> seed_centres(const std::vector<std::array<double, 2>>& pts, int c, std::uint64_t seed) {
  Stream rng(seed, 0, 0, Purpose::Groups, 0);
  std::vector<std::array<double, 2>> centres;
  centres.push_back(pts[rng.below(static_cast<std::uint32_t>(pts.size()))]);
  std::vector<double> d(pts.size());
  while (static_cast<int>(centres.size()) < c) {
    double total = 0.0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      double best = dist2(pts[i], centres[0]);
      for (const auto& ct : centres) best = std::min(best, dist2(pts[i], ct));
      d[i] = best;
      total += best;
    }
    if (total <= 0.0) break;  // fewer distinct points than clusters
    const double target = rng.uniform() * total;
    double acc = 0.0;
    std::size_t pick = pts.size() - 1;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      acc += d[i];
      if (acc > target && d[i] > 0.0) {
        pick = i;
        break;
      }
    }
    if (d[pick] <= 0.0) {  // rounding at the end of the sum: take the farthest point
      pick = static_cast<std::size_t>(std::max_element(d.begin(), d.end()) - d.begin());
    }
    centres.push_back(pts[pick]);
  }
  return centres;
}

// Memberships from centres: u_ij = 1 / sum_k (d_ij / d_ik)^(2/(m-1)). A point on a centre
// belongs to it wholly (split evenly if it sits on several).
void update_memberships(const std::vector<std::array<double, 2>>& pts, const std::vector<std::array<double, 2>>& centres,
                        double m, std::vector<double>& u) {
  const int c = static_cast<int>(centres.size());
  const double power = 1.0 / (m - 1.0);  // applied to squared distances
  std::vector<double> d(c);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    double* row = u.data() + i * c;
    int zeros = 0;
    for (int j = 0; j < c; ++j) {
      d[j] = dist2(pts[i], centres[j]);
      zeros += d[j] == 0.0;
    }
    if (zeros > 0) {
      for (int j = 0; j < c; ++j) row[j] = d[j] == 0.0 ? 1.0 / zeros : 0.0;
      continue;
    }
    double sum = 0.0;
    for (int j = 0; j < c; ++j) {
      row[j] = std::pow(1.0 / d[j], power);
      sum += row[j];
    }
    for (int j = 0; j < c; ++j) row[j] /= sum;
  }
}

}  // namespace

FuzzyCMeansResult fuzzy_cmeans(const std::vector<std::array<double, 2>>& points, const FuzzyCMeansOptions& o) {
  if (points.empty()) throw std::invalid_argument("fuzzy C-means needs at least one point");
  if (o.clusters < 1) throw std::invalid_argument("fuzzy C-means needs at least one cluster");
  if (!(o.fuzzifier > 1.0)) throw std::invalid_argument("fuzzy C-means needs a fuzzifier > 1");
  FuzzyCMeansResult r;
  r.centres = seed_centres(points, std::min<int>(o.clusters, static_cast<int>(points.size())), o.seed);
  r.clusters = static_cast<int>(r.centres.size());
  const int c = r.clusters;
  r.membership.assign(points.size() * c, 0.0);
  update_memberships(points, r.centres, o.fuzzifier, r.membership);

  std::vector<double> next(r.membership.size());
  for (r.iterations = 1; r.iterations <= o.max_iterations; ++r.iterations) {
    for (int j = 0; j < c; ++j) {
      double wx = 0.0, wy = 0.0, w = 0.0;
      for (std::size_t i = 0; i < points.size(); ++i) {
        const double um = std::pow(r.membership[i * c + j], o.fuzzifier);
        wx += um * points[i][0];
        wy += um * points[i][1];
        w += um;
      }
      if (w > 0.0) r.centres[j] = {wx / w, wy / w};
    }
    update_memberships(points, r.centres, o.fuzzifier, next);
    double change = 0.0;
    for (std::size_t k = 0; k < next.size(); ++k) change = std::max(change, std::abs(next[k] - r.membership[k]));
    r.membership.swap(next);
    if (change < o.tolerance) {
      r.converged = true;
      break;
    }
  }
  r.iterations = std::min(r.iterations, o.max_iterations);
  return r;
}

int draw_group(const FuzzyCMeansResult& fcm, std::size_t point, double u) {
  double acc = 0.0;
  for (int j = 0; j < fcm.clusters; ++j) {
    acc += fcm.at(point, j);
    if (acc > u) return j;
  }
  return fcm.clusters - 1;  // rounding left the row's sum a hair under u
}

}  // namespace lp
