#pragma once
// The point-cloud sequence for Houdini and particle tools (docs/export-format.md): one CSV file
// per frame, PREFIX.%04d.csv numbered from `start_number`, one row per instance, columns named
// as Houdini's geometry spreadsheet names attribute components:
//   id,shape,P[x],P[y],P[z],orient[x],orient[y],orient[z],orient[w],pscale,Cd[r],Cd[g],Cd[b]
// in the glTF scene's frame (Y up, metres; Houdini is Y-up too), orient a unit quaternion in
// Houdini's (x, y, z, w) order, pscale the uniform scale of the unit mesh in metres, Cd linear.
// Values are the glTF keys (float32) printed in shortest round-trip form, so a parser gets back
// exactly the numbers the .glb holds.
#include <filesystem>
#include <string>

#include "framework/export/pose_track.h"
#include "framework/pattern/pattern.h"

namespace lp {

struct PointCloudOptions {
  std::filesystem::path prefix;  // "DIR/name": DIR must exist
  int start_number = 1;
};

std::filesystem::path point_cloud_path(const PointCloudOptions& o, long long frame);

// The CSV text of frame `frame`.
std::string point_cloud_csv(const Pattern& base, const PoseTrack& track, long long frame);

// Writes every frame of `track`, each file atomically, numbered from frame `first` on (a chunk of
// a longer track). Returns the total bytes.
std::uintmax_t write_point_clouds(const Pattern& base, const PoseTrack& track, const PointCloudOptions& o,
                                  long long first = 0);

}  // namespace lp
