#include "framework/export/point_cloud.h"

#include <charconv>
#include <cstdio>

#include "framework/core/output_file.h"
#include "framework/export/scene_frame.h"

namespace lp {

namespace fs = std::filesystem;

fs::path point_cloud_path(const PointCloudOptions& o, long long frame) {
  char num[32];
  std::snprintf(num, sizeof num, ".%04lld.csv", o.start_number + frame);
  fs::path p = o.prefix;
  p += num;
  return p;
}

namespace {

void put(std::string& s, float v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, r.ptr);
}
void put(std::string& s, long long v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  s.append(buf, r.ptr);
}

}  // namespace

PointCloudRows point_cloud_rows(const std::vector<ExportLayer>& layers) {
  PointCloudRows rows;
  int first_shape = 0;
  for (const auto& l : layers) {
    for (const Instance& in : l.base->instances) {
      rows.shape.push_back(first_shape + in.shape);
      rows.colour.push_back(srgb_to_linear(in.color));
    }
    first_shape += static_cast<int>(l.shapes->size());
  }
  return rows;
}

std::string point_cloud_csv(const PointCloudRows& rows, const FrameKeys& keys) {
  std::string s = "id,shape,P[x],P[y],P[z],orient[x],orient[y],orient[z],orient[w],pscale,Cd[r],Cd[g],Cd[b]\n";
  s.reserve(s.size() + keys.instances * 110);
  for (std::size_t i = 0; i < keys.instances; ++i) {
    put(s, static_cast<long long>(i));
    s += ',';
    put(s, static_cast<long long>(rows.shape[i]));
    for (int c = 0; c < 3; ++c) s += ',', put(s, keys.translation[i * 3 + c]);
    for (int c = 0; c < 4; ++c) s += ',', put(s, keys.rotation[i * 4 + c]);
    s += ',';
    put(s, keys.scale[i * 3]);
    for (int c = 0; c < 3; ++c) s += ',', put(s, rows.colour[i][c]);
    s += '\n';
  }
  return s;
}

void PointCloudWriter::write(const FrameKeys& keys) {
  const std::string csv = point_cloud_csv(rows_, keys);
  write_file_atomic(point_cloud_path(o_, keys.frame), csv);
  bytes_ += csv.size();
}

}  // namespace lp
