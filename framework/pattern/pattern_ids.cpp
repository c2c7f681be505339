#include "framework/pattern/pattern_ids.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "framework/core/error.h"
#include "framework/pattern/pattern_io.h"

namespace lp {

std::uint64_t next_instance_id(const Pattern& p) {
  if (!p.has_ids) return p.instances.size();
  std::uint64_t next = 0;
  for (const Instance& in : p.instances) next = std::max(next, in.id + 1);
  return next;
}

void ensure_ids(Pattern& p) {
  if (p.has_ids) return;
  for (std::size_t i = 0; i < p.instances.size(); ++i) p.instances[i].id = i;
  p.has_ids = true;
}

std::uint64_t read_instance_id(const Json& v, const std::string& source, const std::string& pointer) {
  const bool whole = v.is_number_unsigned() || (v.is_number_integer() && v.get<long long>() >= 0);
  if (!whole || v.get<std::uint64_t>() > kMaxInstanceId)
    fail_input(source, pointer + " = " + json_excerpt(v) + ": must be an integer in [0, " +
                           std::to_string(kMaxInstanceId) + "] (the instance's identity)");
  return v.get<std::uint64_t>();
}

void check_instance_ids(Pattern& p, const std::vector<char>& given, const std::string& source) {
  const auto n = given.size();
  const auto first_with = std::find(given.begin(), given.end(), char{1});
  p.has_ids = first_with != given.end();
  if (!p.has_ids) return;
  if (const auto without = std::find(given.begin(), given.end(), char{0}); without != given.end())
    fail_input(source, pointer_join("/instances", static_cast<std::size_t>(without - given.begin())) +
                           "/id: missing (instance " + std::to_string(first_with - given.begin()) +
                           " has one: every instance has an id, or none does)");
  // Sorted (id, index) pairs: O(n log n) time and O(n) memory, whatever the ids' range.
  std::vector<std::pair<std::uint64_t, std::size_t>> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = {p.instances[i].id, i};
  std::sort(order.begin(), order.end());
  for (std::size_t k = 1; k < n; ++k) {
    if (order[k].first != order[k - 1].first) continue;
    const std::size_t a = std::min(order[k].second, order[k - 1].second),
                      b = std::max(order[k].second, order[k - 1].second);
    fail_input(source, pointer_join("/instances", b) + "/id = " + std::to_string(order[k].first) + ": duplicate of " +
                           pointer_join("/instances", a) + "/id (ids are identities: each instance has its own)");
  }
}

MotionGroups read_motion_groups(const Json& v, const std::string& source, const std::string& pointer) {
  if (!v.is_object())
    fail_input(source, pointer + " = " + json_excerpt(v) + ": must be {\"fuzzifier\": m, \"centres\": [[x, y], ...]}");
  ObjectReader r(v, source, pointer);
  MotionGroups g;
  g.fuzzifier = r.number("fuzzifier");
  if (!(g.fuzzifier > 1.0 && g.fuzzifier <= 10.0)) r.fail("fuzzifier", "must be in (1, 10] (fuzzy C-means m)");
  const Json* c = r.find("centres");
  if (!c) fail_input(source, pointer + "/centres: required list of [x, y] group centres is missing");
  if (!c->is_array() || c->empty() || c->size() > kMaxMotionGroups)
    r.fail("centres", "must be a list of 1 to " + std::to_string(kMaxMotionGroups) + " group centres [x, y] (pixels)");
  for (std::size_t k = 0; k < c->size(); ++k) {
    const std::string at = pointer_join(r.pointer("centres"), k);
    const Json& xy = (*c)[k];
    if (!xy.is_array() || xy.size() != 2)
      fail_input(source, at + " = " + json_excerpt(xy) + ": must be [x, y] (pixels)");
    std::array<double, 2> centre{};
    for (std::size_t a = 0; a < 2; ++a) {
      centre[a] = read_finite(xy[a], source, pointer_join(at, a));
      if (!(std::abs(centre[a]) <= kMaxPlacement))
        fail_input(source,
                   pointer_join(at, a) + " = " + quote_number(centre[a]) + ": must be within +-1000000 (pixels)");
    }
    g.centres.push_back(centre);
  }
  r.finish();
  return g;
}

Json motion_groups_to_json(const MotionGroups& g) {
  Json centres = Json::array();
  for (const auto& c : g.centres) centres.push_back({c[0], c[1]});
  return {{"fuzzifier", g.fuzzifier}, {"centres", centres}};
}

}  // namespace lp
