#include "framework/shape/outline.h"

#include <cmath>
#include <map>
#include <unordered_map>
#include <utility>

namespace lp {

std::vector<OutlineEdge> boundary_edges(const Mesh& m) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> uses;
  for (const auto& t : m.triangles) {
    for (int k = 0; k < 3; ++k) {
      std::uint32_t a = t[k], b = t[(k + 1) % 3];
      if (a > b) std::swap(a, b);
      ++uses[{a, b}];
    }
  }
  std::vector<OutlineEdge> edges;
  for (const auto& [e, n] : uses) {
    if (n > 2) return {};
    if (n == 1) edges.push_back({e.first, e.second});
  }
  return edges;
}

std::vector<std::uint32_t> convex_loop(const Mesh& m, const std::vector<OutlineEdge>& edges) {
  std::unordered_map<std::uint32_t, std::vector<std::uint32_t>> next;
  for (const auto& e : edges) {
    next[e[0]].push_back(e[1]);
    next[e[1]].push_back(e[0]);
  }
  for (const auto& [v, ns] : next)
    if (ns.size() != 2) return {};
  std::vector<std::uint32_t> loop = {edges[0][0]};
  std::uint32_t prev = edges[0][0], cur = edges[0][1];
  while (cur != loop[0]) {
    if (loop.size() > edges.size()) return {};
    loop.push_back(cur);
    const auto& ns = next[cur];
    const std::uint32_t nxt = ns[0] == prev ? ns[1] : ns[0];
    prev = cur;
    cur = nxt;
  }
  if (loop.size() != edges.size()) return {};  // several loops: holes or islands
  double sign = 0.0;
  const std::size_t n = loop.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d& a = m.positions[loop[i]];
    const Eigen::Vector3d& b = m.positions[loop[(i + 1) % n]];
    const Eigen::Vector3d& c = m.positions[loop[(i + 2) % n]];
    const double cross = (b.x() - a.x()) * (c.y() - b.y()) - (b.y() - a.y()) * (c.x() - b.x());
    if (std::fabs(cross) < 1e-15) continue;
    if (sign == 0.0) sign = cross;
    if (cross * sign < 0.0) return {};
  }
  return loop;
}

}  // namespace lp
