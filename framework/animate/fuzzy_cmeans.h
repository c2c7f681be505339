#pragma once
// Fuzzy C-means (Bezdek 1981) on 2-D points, as the paper groups instance centres: the groups
// overlap a little, which a hard clustering would not give.
#include <array>
#include <atomic>
#include <cstdint>
#include <vector>

#include "framework/optimize/stop.h"

namespace lp {

struct FuzzyCMeansOptions {
  int clusters = 3;
  double fuzzifier = 2.0;   // m > 1; larger means softer memberships
  double tolerance = 1e-6;  // stop when no membership changes by more than this
  int max_iterations = 300;
  std::uint64_t seed = 0;  // deterministic initial centres (k-means++ draws)
  // At most this many points (drawn from the seed's stream) move the centres; every point gets
  // its memberships from the centres found. 100,000 instances in 158 groups took over 60 s on
  // all of them; a sample of 8192 finds the same groups of a dense pattern (tests/animate_fcm_test).
  std::size_t sample = 8192;
  // Checked before every iteration and every seeding step: once set, the centres found so far
  // are kept (converged false, stopped true). The default is the program's SIGINT/SIGTERM flag.
  const std::atomic<bool>* stop = &stop_flag();
};

struct FuzzyCMeansResult {
  std::vector<std::array<double, 2>> centres;  // clusters x 2
  std::vector<double> membership;              // points x clusters, row-major; rows sum to 1
  int iterations = 0;
  bool converged = false;
  bool stopped = false;
  int clusters = 0;
  double at(std::size_t point, int cluster) const { return membership[point * clusters + cluster]; }
};

// `clusters` is reduced to the number of distinct points if there are fewer. Throws
// std::invalid_argument on no points, clusters < 1 or fuzzifier <= 1.
FuzzyCMeansResult fuzzy_cmeans(const std::vector<std::array<double, 2>>& points, const FuzzyCMeansOptions& options);

// The paper's group choice: the first group whose accumulated membership exceeds `u` in [0, 1).
int draw_group(const FuzzyCMeansResult& fcm, std::size_t point, double u);
int draw_group(const double* row, int clusters, double u);

// One point's memberships of fixed centres by the fuzzy C-means formula
// u_j = 1 / sum_k (d_j / d_k)^(2/(m-1)), into `row` (centres.size() values summing to 1): what a
// stored group structure gives an instance from its own centre alone.
void fcm_memberships(const std::array<double, 2>& point, const std::vector<std::array<double, 2>>& centres,
                     double fuzzifier, std::vector<double>& row);

}  // namespace lp
