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

std::string point_cloud_csv(const Pattern& base, const PoseTrack& tr, long long k) {
  std::string s = "id,shape,P[x],P[y],P[z],orient[x],orient[y],orient[z],orient[w],pscale,Cd[r],Cd[g],Cd[b]\n";
  s.reserve(s.size() + tr.instances * 110);
  for (std::size_t i = 0; i < tr.instances; ++i) {
    put(s, static_cast<long long>(i));
    s += ',';
    put(s, static_cast<long long>(base.instances[i].shape));
    const float* t = tr.t(i, k);
    const float* r = tr.r(i, k);
    for (int c = 0; c < 3; ++c) s += ',', put(s, t[c]);
    for (int c = 0; c < 4; ++c) s += ',', put(s, r[c]);
    s += ',';
    put(s, tr.s(i, k)[0]);
    for (int c = 0; c < 3; ++c) s += ',', put(s, srgb_to_linear(base.instances[i].color[c]));
    s += '\n';
  }
  return s;
}

std::uintmax_t write_point_clouds(const Pattern& base, const PoseTrack& tr, const PointCloudOptions& o, long long first) {
  std::uintmax_t bytes = 0;
  for (long long k = 0; k < tr.frames; ++k) {
    const std::string csv = point_cloud_csv(base, tr, k);
    write_file_atomic(point_cloud_path(o, first + k), csv);
    bytes += csv.size();
  }
  return bytes;
}

}  // namespace lp
