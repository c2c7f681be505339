#include "framework/export/pose_track.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "framework/core/error.h"

namespace lp {

std::size_t scene_instances(const std::vector<ExportLayer>& layers) {
  std::size_t n = 0;
  for (const auto& l : layers) n += l.base->instances.size();
  return n;
}

TrackSummary plan_track(const std::vector<ExportLayer>& layers, std::size_t max_bytes) {
  TrackSummary tr;
  tr.instances = scene_instances(layers);
  bool animated = false;
  for (const auto& l : layers) {
    if (!l.poses) continue;
    if (animated && (l.poses->frames() != tr.frames || l.poses->fps() != tr.fps))
      throw std::logic_error("export: the layers' pose sequences differ in frames or fps");
    tr.frames = l.poses->frames();
    tr.fps = l.poses->fps();
    animated = true;
  }
  if (tr.frames < 1) throw std::logic_error("export: a pose sequence of no frames");
  const double keys = static_cast<double>(tr.instances) * static_cast<double>(tr.frames);
  if (keys * kKeyBytes > static_cast<double>(max_bytes))
    fail_input("export", std::to_string(tr.instances) + " instances x " + std::to_string(tr.frames) + " frames need " +
                             std::to_string(static_cast<long long>(keys * kKeyBytes / (1 << 20))) +
                             " MiB of keys, over the limit of " + std::to_string(max_bytes >> 20) +
                             " MiB (export fewer frames, or in parts)");
  return tr;
}

void sample_poses(const std::vector<ExportLayer>& layers, const SceneFrame& frame, TrackSummary& tr,
                  const std::function<void(const FrameKeys&)>& sink) {
  const std::size_t n = tr.instances;
  std::vector<float> t(n * 3), r(n * 4), s(n * 3);
  std::vector<NodeTrs> previous(n);
  tr.first.resize(n);
  tr.max_scale_px = 0.0;
  std::vector<Pattern> poses(layers.size());
  for (long long k = 0; k < tr.frames; ++k) {
    std::size_t i = 0;
    for (std::size_t l = 0; l < layers.size(); ++l) {
      const ExportLayer& layer = layers[l];
      if (layer.poses) layer.poses->pose(k, poses[l]);
      const Pattern& p = layer.poses ? poses[l] : *layer.base;
      if (p.instances.size() != layer.base->instances.size())
        throw std::logic_error("pose source changed the instance count at frame " + std::to_string(k));
      for (const Instance& in : p.instances) {
        const NodeTrs node = node_trs(in, frame, k > 0 ? &previous[i] : nullptr);
        if (k == 0) tr.first[i] = node;
        previous[i] = node;
        for (int c = 0; c < 3; ++c) t[i * 3 + c] = static_cast<float>(node.translation[c]);
        for (int c = 0; c < 4; ++c) r[i * 4 + c] = static_cast<float>(node.rotation[c]);
        for (int c = 0; c < 3; ++c) s[i * 3 + c] = static_cast<float>(node.scale[c]);
        tr.max_scale_px = std::max(tr.max_scale_px, in.scale);
        ++i;
      }
    }
    sink(FrameKeys{k, n, t.data(), r.data(), s.data()});
  }
}

}  // namespace lp
