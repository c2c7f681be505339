#pragma once
// The point-cloud sequence for Houdini, Blender's Geometry Nodes and particle tools
// (docs/export-format.md): one CSV file per frame, PREFIX.%04d.csv numbered from `start_number`,
// one row per instance in node order, columns named as Houdini's geometry spreadsheet names
// attribute components:
//   id,shape,P[x],P[y],P[z],orient[x],orient[y],orient[z],orient[w],pscale,Cd[r],Cd[g],Cd[b]
// in the glTF scene's frame (Y up, metres; Houdini is Y-up too), orient a unit quaternion in
// Houdini's (x, y, z, w) order, pscale the uniform scale of the unit mesh in metres, Cd linear.
// `shape` numbers the scene's shapes layer by layer (a flat scene's are its pattern's), as the
// glTF meshes "shape<S>_colour<C>" do. Values are the glTF keys (float32) printed in shortest
// round-trip form, so a parser gets back exactly the numbers the .glb holds.
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "framework/export/pose_track.h"

namespace lp {

struct PointCloudOptions {
  std::filesystem::path prefix;  // "DIR/name": DIR must exist
  int start_number = 1;
};

std::filesystem::path point_cloud_path(const PointCloudOptions& o, long long frame);

// Each instance's scene-wide shape number and linear colour, in node order.
struct PointCloudRows {
  std::vector<int> shape;
  std::vector<std::array<float, 3>> colour;
};
PointCloudRows point_cloud_rows(const std::vector<ExportLayer>& layers);

// The CSV text of one frame.
std::string point_cloud_csv(const PointCloudRows& rows, const FrameKeys& keys);

// A sink for sample_poses: writes each frame's file atomically as it comes.
class PointCloudWriter {
 public:
  PointCloudWriter(const std::vector<ExportLayer>& layers, PointCloudOptions options)
      : rows_(point_cloud_rows(layers)), o_(std::move(options)) {}
  void write(const FrameKeys& keys);
  std::uintmax_t bytes() const { return bytes_; }

 private:
  PointCloudRows rows_;
  PointCloudOptions o_;
  std::uintmax_t bytes_ = 0;
};

}  // namespace lp
