#pragma once
// Fuzzy C-means (Bezdek 1981) on 2-D points, as the paper groups instance centres: the groups
// overlap a little, which a hard clustering would not give.
#include <array>
#include <cstdint>
#include <vector>

namespace lp {

struct FuzzyCMeansOptions {
  int clusters = 3;
  double fuzzifier = 2.0;    // m > 1; larger means softer memberships
  double tolerance = 1e-6;   // stop when no membership changes by more than this
  int max_iterations = 300;
  std::uint64_t seed = 0;    // deterministic initial centres (k-means++ draws)
};

struct FuzzyCMeansResult {
  std::vector<std::array<double, 2>> centres;  // clusters x 2
  std::vector<double> membership;              // points x clusters, row-major; rows sum to 1
  int iterations = 0;
  bool converged = false;
  int clusters = 0;
  double at(std::size_t point, int cluster) const { return membership[point * clusters + cluster]; }
};

// `clusters` is reduced to the number of distinct points if there are fewer. Throws
// std::invalid_argument on no points, clusters < 1 or fuzzifier <= 1.
FuzzyCMeansResult fuzzy_cmeans(const std::vector<std::array<double, 2>>& points, const FuzzyCMeansOptions& options);

// The paper's group choice: the first group whose accumulated membership exceeds `u` in [0, 1).
int draw_group(const FuzzyCMeansResult& fcm, std::size_t point, double u);

}  // namespace lp
