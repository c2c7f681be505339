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

PoseTrack sample_poses_in_chunks(const Pattern& base, PoseSequence* poses, const SceneFrame& frame, std::size_t max_bytes,
                                 long long chunk_frames, const PoseChunkSink& sink) {
  PoseTrack tr;
  tr.frames = poses ? poses->frames() : 1;
  tr.fps = poses ? poses->fps() : 0.0;
  tr.instances = base.instances.size();
  if (tr.frames < 1) throw std::logic_error("sample_poses: a pose sequence of no frames");
  if (chunk_frames < 1) throw std::logic_error("sample_poses: chunks of no frames");
  const double keys = static_cast<double>(tr.instances) * static_cast<double>(tr.frames);
  if (keys * kKeyBytes > static_cast<double>(max_bytes))
    fail_input("--frames", std::to_string(tr.instances) + " instances x " + std::to_string(tr.frames) + " frames need " +
                               std::to_string(static_cast<long long>(keys * kKeyBytes / (1 << 20))) +
                               " MiB of keys, over the limit of " + std::to_string(max_bytes >> 20) +
                               " MiB (export fewer frames, or in parts)");
  tr.first.resize(tr.instances);

  PoseTrack chunk;
  chunk.fps = tr.fps;
  chunk.instances = tr.instances;
  Pattern pose;
  std::vector<NodeTrs> previous(tr.instances);
  for (long long first = 0; first < tr.frames; first += chunk_frames) {
    chunk.frames = std::min(chunk_frames, tr.frames - first);
    const std::size_t n = tr.instances * static_cast<std::size_t>(chunk.frames);
    chunk.translation.resize(n * 3);
    chunk.rotation.resize(n * 4);
    chunk.scale.resize(n * 3);
    for (long long kl = 0; kl < chunk.frames; ++kl) {
      const long long k = first + kl;
      if (poses) poses->pose(k, pose);
      const Pattern& p = poses ? pose : base;
      if (p.instances.size() != tr.instances)
        throw std::logic_error("pose source changed the instance count at frame " + std::to_string(k));
      for (std::size_t i = 0; i < tr.instances; ++i) {
        const NodeTrs node = node_trs(p.instances[i], frame, k > 0 ? &previous[i] : nullptr);
        if (k == 0) tr.first[i] = node;
        previous[i] = node;
        store(chunk, i, kl, node);
        tr.max_scale_px = std::max(tr.max_scale_px, p.instances[i].scale);
      }
    }
    if (first == 0) chunk.first = tr.first;
    chunk.max_scale_px = tr.max_scale_px;
    sink(first, chunk);
  }
  return tr;
}

PoseTrack sample_poses(const Pattern& base, PoseSequence* poses, const SceneFrame& frame, std::size_t max_bytes) {
  PoseTrack whole;
  const long long frames = poses ? std::max(1LL, poses->frames()) : 1;
  PoseTrack tr = sample_poses_in_chunks(base, poses, frame, max_bytes, frames, [&](long long, PoseTrack& chunk) {
    whole.translation = std::move(chunk.translation);
    whole.rotation = std::move(chunk.rotation);
    whole.scale = std::move(chunk.scale);
  });
  tr.translation = std::move(whole.translation);
  tr.rotation = std::move(whole.rotation);
  tr.scale = std::move(whole.scale);
  return tr;
}

}  // namespace lp
