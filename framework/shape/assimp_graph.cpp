// The node graph a COLLADA or FBX file declares, walked before assimp builds its tree from it.
// Assimp builds both trees by recursion that follows every reference with no cycle check (a
// cycle recursed until the stack ran out: a crash) and copies a node once per reference (a
// chain of nodes each used twice multiplies to 2^depth), so here: no cycle, at most
// kMaxNodeDepth levels, at most max_nodes nodes once expanded. Walked without recursion.
#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "framework/core/error.h"
#include "framework/shape/assimp_internal.h"

namespace lp::assimp_detail {

void check_node_graph(const NodeGraph& g, const std::string& name, const std::string& cyclic, const std::string& what,
                      const AssimpLimits& limits) {
  const std::size_t n = g.children.size();
  std::vector<char> state(n, 0);  // 0 unseen, 1 on the path, 2 done
  // A node's expanded subtree: its node count (saturating past the limit) and its height.
  std::vector<std::uint64_t> size(n, 1), depth(n, 1);
  std::uint64_t total = 0;
  for (std::size_t root = 0; root < n; ++root) {
    if (state[root] != 0) continue;
    std::vector<std::pair<std::size_t, std::size_t>> stack{{root, 0}};  // node, next child
    state[root] = 1;
    while (!stack.empty()) {
      const std::size_t v = stack.back().first;
      if (stack.back().second < g.children[v].size()) {
        const std::size_t c = g.children[v][stack.back().second++];
        if (state[c] == 1) fail_input(name, cyclic);
        if (state[c] == 0) {
          state[c] = 1;
          stack.push_back({c, 0});
        }
        continue;
      }
      for (std::size_t c : g.children[v]) {
        size[v] = std::min<std::uint64_t>(size[v] + size[c], limits.max_nodes + 1);
        depth[v] = std::max(depth[v], depth[c] + 1);
      }
      state[v] = 2;
      stack.pop_back();
    }
    if (!g.has_parent[root]) total = std::min<std::uint64_t>(total + size[root], limits.max_nodes + 1);
    if (depth[root] > static_cast<std::uint64_t>(kMaxNodeDepth))
      fail_input(name, what + " are nested deeper than " + std::to_string(kMaxNodeDepth) + " levels");
  }
  if (total > limits.max_nodes)
    fail_input(name, what + " are more than " + std::to_string(limits.max_nodes) + " (the limit)");
}

}  // namespace lp::assimp_detail
