#pragma once
// Every frame's node transforms, sampled once from each layer's PoseSequence (which can be walked
// only once, in order) and handed frame by frame to whoever stores them: the glTF writer streams
// them into its buffer, the point-cloud writer prints them. Nothing here keeps more than one
// frame, so memory does not grow with the frame count. Keys are glTF's float32: 40 bytes per
// instance per frame (12 translation, 16 rotation, 12 scale).
#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "framework/export/pose_sequence.h"
#include "framework/export/scene_frame.h"
#include "framework/pattern/pattern.h"
#include "framework/shape/shape.h"

namespace lp {

// One layer of an exported scene; a scene without layers is one layer without a name.
struct ExportLayer {
  std::string name;
  const Pattern* base = nullptr;
  const ShapeSet* shapes = nullptr;  // indexed by the base's Instance::shape
  PoseSequence* poses = nullptr;     // null: the layer holds still (its base pattern every frame)
};

// The scene's instances in node order: layer by layer, each in its pattern's order.
std::size_t scene_instances(const std::vector<ExportLayer>& layers);

// One frame's keys of every instance in node order: 3, 4 and 3 floats per instance.
struct FrameKeys {
  long long frame = 0;
  std::size_t instances = 0;
  const float* translation = nullptr;
  const float* rotation = nullptr;
  const float* scale = nullptr;
};

inline constexpr std::size_t kKeyBytes = (3 + 4 + 3) * sizeof(float);

struct TrackSummary {
  long long frames = 1;
  double fps = 0.0;  // 0 when not animated
  std::size_t instances = 0;
  std::vector<NodeTrs> first;  // frame 0 in double precision: the nodes' rest transforms
  double max_scale_px = 0.0;   // over every frame, for the camera's depth range
};

// The frame count and fps the layers' poses share (1 and 0 when none is animated); InputError
// naming "export" when they differ or when the keys would exceed `max_bytes`.
TrackSummary plan_track(const std::vector<ExportLayer>& layers, std::size_t max_bytes);

// Walks every frame of every layer once, in order, handing each frame's keys to `sink`.
// Rotations keep hemisphere continuity from key to key. Fills `summary`'s first and max_scale_px.
void sample_poses(const std::vector<ExportLayer>& layers, const SceneFrame& frame, TrackSummary& summary,
                  const std::function<void(const FrameKeys&)>& sink);

}  // namespace lp
