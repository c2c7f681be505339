#pragma once
// The scene's glTF JSON side (nodes, meshes, materials, accessors, animation, camera), built
// over a planned buffer layout. Internal to framework/export: the model has no buffers, the
// writer adds the one buffer's entry and streams its bytes (gltf_write.cpp).
#include <vector>

#include <tiny_gltf.h>

#include "framework/export/gltf_buffer.h"
#include "framework/export/pose_track.h"
#include "framework/export/scene_frame.h"

namespace lp::gltf_detail {

tinygltf::Model build_model(const std::vector<ExportLayer>& layers, const BufferLayout& layout,
                            const TrackSummary& track, const SceneFrame& frame);

}  // namespace lp::gltf_detail
