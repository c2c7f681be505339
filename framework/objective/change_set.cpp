#include "framework/objective/change_set.h"

#include <algorithm>
#include <iterator>
#include <stdexcept>

namespace lp {

namespace {

// O(replaced + removed): both lists ascend, so one merge walk finds an index in both.
void check(const ChangeSet& c, std::size_t n) {
  auto in_range = [n](std::int32_t i) { return i >= 0 && static_cast<std::size_t>(i) < n; };
  for (std::size_t k = 0; k < c.replaced.size(); ++k) {
    const std::int32_t i = c.replaced[k].first;
    if (!in_range(i)) throw std::invalid_argument("apply_change: replaced index out of range");
    if (k > 0 && c.replaced[k - 1].first >= i)
      throw std::invalid_argument("apply_change: replaced indices must ascend");
  }
  for (std::size_t k = 0; k < c.removed.size(); ++k) {
    const std::int32_t i = c.removed[k];
    if (!in_range(i)) throw std::invalid_argument("apply_change: removed index out of range");
    if (k > 0 && c.removed[k - 1] >= i) throw std::invalid_argument("apply_change: removed indices must ascend");
  }
  for (std::size_t a = 0, b = 0; a < c.replaced.size() && b < c.removed.size();) {
    if (c.replaced[a].first == c.removed[b])
      throw std::invalid_argument("apply_change: an index both replaced and removed");
    c.replaced[a].first < c.removed[b] ? ++a : ++b;
  }
}

}  // namespace

void apply_change(Pattern& p, const ChangeSet& c) {
  check(c, p.instances.size());
  // Fresh ids come from above every id the reference held, removed ones included, so an id is
  // never reused within one change; the count decides nothing, so it is the same on any thread.
  const std::uint64_t first_new = p.has_ids && !c.added.empty() ? next_instance_id(p) : 0;
  for (const auto& [i, inst] : c.replaced) {
    Instance& target = p.instances[static_cast<std::size_t>(i)];
    const std::uint64_t id = target.id;
    target = inst;
    target.id = id;  // a replacement is the same instance moved, scaled or reshaped
  }
  if (!c.removed.empty()) {
    // One compaction pass: each kept instance moves down past the removed ones before it.
    std::size_t write = static_cast<std::size_t>(c.removed.front()), next = 0;
    for (std::size_t read = write; read < p.instances.size(); ++read) {
      if (next < c.removed.size() && static_cast<std::size_t>(c.removed[next]) == read) {
        ++next;
        continue;
      }
      p.instances[write++] = p.instances[read];
    }
    p.instances.resize(write);
  }
  const std::size_t before = p.instances.size();
  p.instances.insert(p.instances.end(), c.added.begin(), c.added.end());
  // Without identities ids stay 0 (the index stands in), whatever the added instances carried.
  for (std::size_t k = before; k < p.instances.size(); ++k)
    p.instances[k].id = p.has_ids ? first_new + (k - before) : 0;
}

void apply_change(const Pattern& reference, const ChangeSet& c, Pattern& out) {
  out.width = reference.width;
  out.height = reference.height;
  out.has_ids = reference.has_ids;
  if (out.groups != reference.groups) out.groups = reference.groups;
  if (out.shapes != reference.shapes) out.shapes = reference.shapes;
  out.instances.assign(reference.instances.begin(), reference.instances.end());
  apply_change(out, c);
}

bool share_instances(const ChangeSet& a, const ChangeSet& b) {
  auto names = [](const ChangeSet& c, std::int32_t i) {
    if (std::binary_search(c.removed.begin(), c.removed.end(), i)) return true;
    return std::binary_search(c.replaced.begin(), c.replaced.end(), std::pair<std::int32_t, Instance>{i, {}},
                              [](const auto& x, const auto& y) { return x.first < y.first; });
  };
  for (const auto& r : a.replaced)
    if (names(b, r.first)) return true;
  for (std::int32_t i : a.removed)
    if (names(b, i)) return true;
  return false;
}

void merge_changes(ChangeSet& a, const ChangeSet& b) {
  std::vector<std::pair<std::int32_t, Instance>> replaced;
  replaced.reserve(a.replaced.size() + b.replaced.size());
  std::merge(a.replaced.begin(), a.replaced.end(), b.replaced.begin(), b.replaced.end(), std::back_inserter(replaced),
             [](const auto& x, const auto& y) { return x.first < y.first; });
  a.replaced = std::move(replaced);
  std::vector<std::int32_t> removed;
  removed.reserve(a.removed.size() + b.removed.size());
  std::merge(a.removed.begin(), a.removed.end(), b.removed.begin(), b.removed.end(), std::back_inserter(removed));
  a.removed = std::move(removed);
  a.added.insert(a.added.end(), b.added.begin(), b.added.end());
}

}  // namespace lp
