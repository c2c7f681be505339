#pragma once
// What the headless Blender tests share (export_blender_test, export_blender_points_test):
// lightplan's transform of a node as Blender holds it after the glTF importer's Y-up to Z-up
// conversion, and the one JSON line a probe script prints.
#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "framework/export/scene_frame.h"
#include "tests/support/test_support.h"

namespace lp::test {

// C M C^T, with M the node's glTF matrix and C glTF (x, y, z) -> Blender (x, -z, y).
Eigen::Matrix4d blender_world_matrix(const NodeTrs& node);

// The JSON after "LIGHTPLAN_JSON " on Blender's stdout; a null value (and a test failure) if absent.
nlohmann::json probe_json(const CliResult& blender);

}  // namespace lp::test
