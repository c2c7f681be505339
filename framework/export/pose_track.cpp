#include "framework/export/pose_track.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "framework/core/error.h"

namespace lp {

namespace {

void store(PoseTrack& tr, std::size_t i, long long k, const NodeTrs& n) {
  float* t = &tr.translation[(i * tr.frames + k) * 3];
  float* r = &tr.rotation[(i * tr.frames + k) * 4];
  float* s = &tr.scale[(i * tr.frames + k) * 3];
  for (int c = 0; c < 3; ++c) t[c] = static_cast<float>(n.translation[c]);
  for (int c = 0; c < 4; ++c) r[c] = static_cast<float>(n.rotation[c]);
  for (int c = 0; c < 3; ++c) s[c] = static_cast<float>(n.scale[c]);
}

}  // namespace

PoseTrack sample_poses(const Pattern& base, PoseSequence* poses, const SceneFrame& frame, std::size_t max_bytes) {
  PoseTrack tr;
  tr.frames = poses ? poses->frames() : 1;
  tr.fps = poses ? poses->fps() : 0.0;
  tr.instances = base.instances.size();
  if (tr.frames < 1) throw std::logic_error("sample_poses: a pose sequence of no frames");
  const double keys = static_cast<double>(tr.instances) * static_cast<double>(tr.frames);
  if (keys * kKeyBytes > static_cast<double>(max_bytes))
    fail_input("export", std::to_string(tr.instances) + " instances x " + std::to_string(tr.frames) + " frames need " +
                             std::to_string(static_cast<long long>(keys * kKeyBytes / (1 << 20))) +
                             " MiB of keys, over the limit of " + std::to_string(max_bytes >> 20) +
                             " MiB (export fewer frames, or in parts)");
  const std::size_t n = tr.instances * static_cast<std::size_t>(tr.frames);
  tr.translation.resize(n * 3);
  tr.rotation.resize(n * 4);
  tr.scale.resize(n * 3);
  tr.first.resize(tr.instances);

  Pattern pose;
  std::vector<NodeTrs> previous(tr.instances);
  for (long long k = 0; k < tr.frames; ++k) {
    if (poses) poses->pose(k, pose);
    const Pattern& p = poses ? pose : base;
    if (p.instances.size() != tr.instances)
      throw std::logic_error("pose source changed the instance count at frame " + std::to_string(k));
    for (std::size_t i = 0; i < tr.instances; ++i) {
      const NodeTrs node = node_trs(p.instances[i], frame, k > 0 ? &previous[i] : nullptr);
      if (k == 0) tr.first[i] = node;
      previous[i] = node;
      store(tr, i, k, node);
      tr.max_scale_px = std::max(tr.max_scale_px, p.instances[i].scale);
    }
  }
  return tr;
}

}  // namespace lp
