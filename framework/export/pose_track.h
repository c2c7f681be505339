#pragma once
// Every frame's node transforms, sampled once from a PoseSequence (which can be walked only once,
// in order) so the glTF and the point-cloud writers share them. Stored as glTF keys (float32),
// instance-major: instance i's keys for frames 0..F-1 are contiguous, which is what a glTF
// sampler's output accessor is. 40 bytes per instance per frame.
#include <cstddef>
#include <functional>
#include <vector>

#include "framework/export/pose_sequence.h"
#include "framework/export/scene_frame.h"
#include "framework/pattern/pattern.h"

namespace lp {

struct PoseTrack {
  long long frames = 1;
  double fps = 0.0;            // 0 when not animated
  std::size_t instances = 0;
  std::vector<NodeTrs> first;  // frame 0 in double precision: the nodes' rest transforms
  std::vector<float> translation, rotation, scale;  // 3, 4, 3 floats per (instance, frame)
  double max_scale_px = 0.0;   // over every frame, for the camera's depth range

  const float* t(std::size_t i, long long k) const { return &translation[(i * frames + k) * 3]; }
  const float* r(std::size_t i, long long k) const { return &rotation[(i * frames + k) * 4]; }
  const float* s(std::size_t i, long long k) const { return &scale[(i * frames + k) * 3]; }
};

// Bytes one instance-frame costs in the glTF buffer (translation, rotation, scale keys).
inline constexpr std::size_t kKeyBytes = (3 + 4 + 3) * sizeof(float);

// The track of `poses` (null: the base pattern, one frame). Rotations keep hemisphere continuity
// from key to key. Fails (InputError) when the keys alone would exceed `max_bytes`.
PoseTrack sample_poses(const Pattern& base, PoseSequence* poses, const SceneFrame& frame, std::size_t max_bytes);

// The same keys, handed to `sink` a few frames at a time so that they need not all be in memory
// at once (export streams them to disk): each chunk is a PoseTrack of every instance over frames
// [first, first + chunk.frames), at most `chunk_frames` of them. Returns the track without keys:
// frames, fps, instances, the rest transforms and max_scale_px, which need every frame.
// The sink may take the chunk's keys (move them out).
using PoseChunkSink = std::function<void(long long first, PoseTrack& chunk)>;
PoseTrack sample_poses_in_chunks(const Pattern& base, PoseSequence* poses, const SceneFrame& frame, std::size_t max_bytes,
                                 long long chunk_frames, const PoseChunkSink& sink);

}  // namespace lp
