#include "framework/animate/fuzzy_cmeans.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include "framework/core/rng.h"

namespace lp {

namespace {

using Point = std::array<double, 2>;

// Points per block of the parallel loops: the centres' sums are added block by block in a fixed
// order, so the result does not depend on the number of threads.
constexpr std::size_t kBlock = 512;

double dist2(const Point& a, const Point& b) {
  const double dx = a[0] - b[0], dy = a[1] - b[1];
  return dx * dx + dy * dy;
}

bool stopping(const FuzzyCMeansOptions& o) { return o.stop && o.stop->load(std::memory_order_relaxed); }

// The points that move the centres: all of them, or `sample` distinct ones drawn from the seed's
// stream (a partial Fisher-Yates shuffle), kept in their original order.
std::vector<Point> fitting_points(const std::vector<Point>& pts, const FuzzyCMeansOptions& o) {
  if (o.sample == 0 || pts.size() <= o.sample) return pts;
  Stream rng(o.seed, 0, 0, Purpose::Groups, 2);
  std::vector<std::uint32_t> index(pts.size());
  for (std::size_t i = 0; i < index.size(); ++i) index[i] = static_cast<std::uint32_t>(i);
  for (std::size_t i = 0; i < o.sample; ++i)
    std::swap(index[i], index[i + rng.below(static_cast<std::uint32_t>(pts.size() - i))]);
  std::sort(index.begin(), index.begin() + static_cast<std::ptrdiff_t>(o.sample));
  std::vector<Point> out(o.sample);
  for (std::size_t i = 0; i < o.sample; ++i) out[i] = pts[index[i]];
  return out;
}

// k-means++ seeding: spread-out starting centres make the fixed point found independent of luck
// for well-separated data, and the draws come from the run's own stream. Each point's distance to
// its nearest centre is updated with the newest centre only.
std::vector<Point> seed_centres(const std::vector<Point>& pts, int c, const FuzzyCMeansOptions& o) {
  Stream rng(o.seed, 0, 0, Purpose::Groups, 0);
  std::vector<Point> centres;
  centres.push_back(pts[rng.below(static_cast<std::uint32_t>(pts.size()))]);
  std::vector<double> d(pts.size(), std::numeric_limits<double>::infinity());
  while (static_cast<int>(centres.size()) < c && !stopping(o)) {
    double total = 0.0;
    for (std::size_t i = 0; i < pts.size(); ++i) {
      d[i] = std::min(d[i], dist2(pts[i], centres.back()));
      total += d[i];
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

// One point's memberships from the centres: u_j = 1 / sum_k (d_j / d_k)^(2/(m-1)). A point on a
// centre belongs to it wholly (split evenly if it sits on several). `d` is scratch of c doubles.
void memberships_of(const Point& p, const std::vector<Point>& centres, double power, double* row, double* d) {
  const int c = static_cast<int>(centres.size());
  int zeros = 0;
  for (int j = 0; j < c; ++j) {
    d[j] = dist2(p, centres[j]);
    zeros += d[j] == 0.0;
  }
  if (zeros > 0) {
    for (int j = 0; j < c; ++j) row[j] = d[j] == 0.0 ? 1.0 / zeros : 0.0;
    return;
  }
  double sum = 0.0;
  for (int j = 0; j < c; ++j) {
    row[j] = power == 1.0 ? 1.0 / d[j] : std::pow(1.0 / d[j], power);  // power is 1 for the usual m = 2
    sum += row[j];
  }
  for (int j = 0; j < c; ++j) row[j] /= sum;
}

void update_memberships(const std::vector<Point>& pts, const std::vector<Point>& centres, double m,
                        std::vector<double>& u) {
  const std::size_t c = centres.size();
  const double power = 1.0 / (m - 1.0);  // applied to squared distances
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, pts.size(), kBlock),
                    [&](const tbb::blocked_range<std::size_t>& r) {
                      std::vector<double> d(c);
                      for (std::size_t i = r.begin(); i < r.end(); ++i)
                        memberships_of(pts[i], centres, power, u.data() + i * c, d.data());
                    });
}

// New centres: the membership^m weighted means, summed per block of points in parallel, the
// blocks then added in order.
void update_centres(const std::vector<Point>& pts, const std::vector<double>& u, double m,
                    std::vector<Point>& centres) {
  const std::size_t c = centres.size(), blocks = (pts.size() + kBlock - 1) / kBlock;
  std::vector<double> sums(blocks * c * 3, 0.0);  // per block and cluster: sum um*x, um*y, um
  tbb::parallel_for(std::size_t{0}, blocks, [&](std::size_t b) {
    double* s = sums.data() + b * c * 3;
    for (std::size_t i = b * kBlock; i < std::min(pts.size(), (b + 1) * kBlock); ++i) {
      const double* row = u.data() + i * c;
      for (std::size_t j = 0; j < c; ++j) {
        const double um = m == 2.0 ? row[j] * row[j] : std::pow(row[j], m);
        s[3 * j] += um * pts[i][0];
        s[3 * j + 1] += um * pts[i][1];
        s[3 * j + 2] += um;
      }
    }
  });
  for (std::size_t j = 0; j < c; ++j) {
    double wx = 0.0, wy = 0.0, w = 0.0;
    for (std::size_t b = 0; b < blocks; ++b) {
      const double* s = sums.data() + (b * c + j) * 3;
      wx += s[0];
      wy += s[1];
      w += s[2];
    }
    if (w > 0.0) centres[j] = {wx / w, wy / w};
  }
}

}  // namespace

FuzzyCMeansResult fuzzy_cmeans(const std::vector<Point>& points, const FuzzyCMeansOptions& o) {
  if (points.empty()) throw std::invalid_argument("fuzzy C-means needs at least one point");
  if (o.clusters < 1) throw std::invalid_argument("fuzzy C-means needs at least one cluster");
  if (!(o.fuzzifier > 1.0)) throw std::invalid_argument("fuzzy C-means needs a fuzzifier > 1");
  const std::vector<Point> fit = fitting_points(points, o);
  FuzzyCMeansResult r;
  r.centres = seed_centres(fit, std::min<int>(o.clusters, static_cast<int>(fit.size())), o);
  r.clusters = static_cast<int>(r.centres.size());
  std::vector<double> u(fit.size() * r.centres.size()), next(u.size());
  update_memberships(fit, r.centres, o.fuzzifier, u);

  for (r.iterations = 1; r.iterations <= o.max_iterations; ++r.iterations) {
    if (stopping(o)) break;
    update_centres(fit, u, o.fuzzifier, r.centres);
    update_memberships(fit, r.centres, o.fuzzifier, next);
    double change = 0.0;
    for (std::size_t k = 0; k < next.size(); ++k) change = std::max(change, std::abs(next[k] - u[k]));
    u.swap(next);
    if (change < o.tolerance) {
      r.converged = true;
      break;
    }
  }
  r.stopped = stopping(o);
  r.iterations = std::min(r.iterations, o.max_iterations);
  if (fit.size() == points.size()) {
    r.membership = std::move(u);
  } else {
    r.membership.resize(points.size() * r.centres.size());
    update_memberships(points, r.centres, o.fuzzifier, r.membership);
  }
  return r;
}

int draw_group(const double* row, int clusters, double u) {
  double acc = 0.0;
  for (int j = 0; j < clusters; ++j) {
    acc += row[j];
    if (acc > u) return j;
  }
  return clusters - 1;  // rounding left the row's sum a hair under u
}

int draw_group(const FuzzyCMeansResult& fcm, std::size_t point, double u) {
  return draw_group(fcm.membership.data() + point * static_cast<std::size_t>(fcm.clusters), fcm.clusters, u);
}

void fcm_memberships(const Point& point, const std::vector<Point>& centres, double fuzzifier,
                     std::vector<double>& row) {
  row.resize(centres.size());
  thread_local std::vector<double> d;  // scratch: called once per instance or fitting point
  d.resize(centres.size());
  memberships_of(point, centres, 1.0 / (fuzzifier - 1.0), row.data(), d.data());
}

}  // namespace lp
