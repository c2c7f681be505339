// in_motion's keys of a change's new instances, and the reference's keys and sampled offsets kept along
// (in_motion_state.h).
#include "framework/animate/in_motion_state.h"

#include <cstdint>
#include <vector>

namespace lp {

namespace {

// Drops the `stride` entries of each index in `removed` (ascending) in one compaction pass, as
// apply_change() does: erasing them one by one would move the tail once per removal.
template <class T>
void erase_ascending(std::vector<T>& v, const std::vector<std::int32_t>& removed, std::size_t stride) {
  std::size_t write = static_cast<std::size_t>(removed.front()) * stride, next = 0;
  for (std::size_t i = static_cast<std::size_t>(removed.front()); i * stride < v.size(); ++i) {
    if (next < removed.size() && static_cast<std::size_t>(removed[next]) == i) {
      ++next;
      continue;
    }
    for (std::size_t k = 0; k < stride; ++k) v[write++] = v[i * stride + k];
  }
  v.resize(write);
}

}  // namespace

void in_motion_detail::change_keys(const IdentityMotion& m, const InMotionState& st, const Pattern& reference,
                                   const ChangeSet& c, std::vector<MotionKey>& keys) {
  keys.clear();
  for (const auto& [index, value] : c.replaced) {
    const auto i = static_cast<std::size_t>(index);
    const Instance& was = reference.instances[i];
    MotionKey key = st.keys[i];
    if (value.x != was.x || value.y != was.y) key.group = m.group_at(value.x, value.y, st.group_draws[i]);
    keys.push_back(key);
  }
  for (std::size_t j = 0; j < c.added.size(); ++j) {
    Instance in = c.added[j];
    in.id = st.next_id + j;
    keys.push_back(m.key(in));
  }
}

void in_motion_detail::follow_keys(const IdentityMotion& m, const ChangeSet& c, const std::vector<MotionKey>& keys,
                                   const std::vector<long long>& times, InMotionState& st) {
  // A replacement keeps its id, so its draws and sampled offsets; only its group may change.
  for (std::size_t j = 0; j < c.replaced.size(); ++j) st.keys[static_cast<std::size_t>(c.replaced[j].first)] = keys[j];
  if (!c.removed.empty()) {
    erase_ascending(st.keys, c.removed, 1);
    erase_ascending(st.group_draws, c.removed, 1);
    erase_ascending(st.sampled, c.removed, times.size());
  }
  for (std::size_t j = 0; j < c.added.size(); ++j) {
    st.keys.push_back(keys[c.replaced.size() + j]);
    st.group_draws.push_back(m.id_draws(st.next_id + j).group_draw);
    append_sampled(m, st.keys.back(), times, st);
  }
}

void in_motion_detail::append_sampled(const IdentityMotion& m, const MotionKey& key,
                                      const std::vector<long long>& times, InMotionState& st) {
  const IdentityMotion::Rows r = m.rows(key);
  for (const long long t : times) st.sampled.push_back(m.offset_at(r, t));
}

}  // namespace lp
