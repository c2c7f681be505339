#pragma once
// in_motion's reference state and per-thread working memory (internal to in_motion_objective.cpp).
#include <memory>
#include <vector>

#include <tbb/enumerable_thread_specific.h>

#include "framework/animate/identity_motion.h"
#include "framework/animate/visible_motion_term.h"
#include "framework/objective/objective.h"

namespace lp::in_motion_detail {

struct InMotionScratch final : ObjectiveScratch {
  std::unique_ptr<ObjectiveScratch> base;
  Pattern posed;
  std::vector<MotionKey> keys;             // evaluate(): per instance; changes: per new instance
  std::vector<IdentityMotion::Rows> rows;  // changes: where each new instance's keys point in the tables
  ChangeSet change;                        // a change posed in one frame
  // With the motion term: the pattern and the change posed in each frame's follower.
  Pattern posed_next;
  ChangeSet next_change;
  VisibleMotionScratch motion;
};

// What one thread needs to move one frame's state (apply_change moves the frames in parallel).
struct FrameApplyScratch {
  std::unique_ptr<ObjectiveScratch> base;
  ChangeSet change;       // the change posed in that frame
  ChangeSet next_change;  // and in its follower (motion term)
  VisibleMotionScratch motion;
};

struct InMotionState final : ReferenceState {
  std::vector<std::unique_ptr<ReferenceState>> frames;  // the base's state of each sampled frame
  std::vector<Pattern> posed;                           // the reference posed in each
  // With the motion term: each frame's follower posed, and the pair's coverage planes.
  std::vector<Pattern> posed_next;
  std::vector<VisibleMotionPair> pairs;
  std::unique_ptr<ReferenceState> rest;  // the base's state of the reference at rest (rest_weight > 0)
  // next_instance_id(reference): an addition's fresh id, kept here since finding it reads every instance.
  std::uint64_t next_id = 0;
  // The reference's instances' keys and their ids' group draws, in pattern order: a replacement
  // keeps its id, so its key needs no draw again, and nothing new at all if it keeps its centre.
  std::vector<MotionKey> keys;
  std::vector<double> group_draws;
  // Instance i's signal offsets at the T sampled frames, [i T + k]: the id's, so a replacement's
  // too, read from here and not from a table row a period long (cold in the loop).
  std::vector<IdentityMotion::StoredOffset> sampled;
  tbb::enumerable_thread_specific<std::unique_ptr<FrameApplyScratch>> apply_scratch;  // made on first use
};

inline InMotionScratch& in_motion_scratch(ObjectiveScratch& s) { return static_cast<InMotionScratch&>(s); }

// Keys of a change's new instances: replacements keep the replaced one's id (its key and draws
// in `st`), additions get fresh ones from st.next_id.
void change_keys(const IdentityMotion& m, const InMotionState& st, const Pattern& reference, const ChangeSet& c,
                 std::vector<MotionKey>& keys);
// st.keys and st.group_draws after `c`, whose new instances' keys are `keys` (apply_change's order).
void follow_keys(const IdentityMotion& m, const ChangeSet& c, const std::vector<MotionKey>& keys,
                 const std::vector<long long>& times, InMotionState& st);
// sampled's T entries of a key, appended.
void append_sampled(const IdentityMotion& m, const MotionKey& key, const std::vector<long long>& times,
                    InMotionState& st);

}  // namespace lp::in_motion_detail
