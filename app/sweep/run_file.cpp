#include "app/sweep/run_file.h"

#include <hdf5.h>

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "framework/core/error.h"
#include "framework/track/hdf5_recorder.h"
#include "framework/track/hdf5_util.h"

namespace lp {

namespace fs = std::filesystem;
using h5::check;
using h5::Handle;

namespace {

Handle open_reader(const fs::path& path) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  Handle fapl(check(H5Pcreate(H5P_FILE_ACCESS), "create file access properties"), H5Pclose);
  h5::check_status(H5Pset_libver_bounds(fapl, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST), "set format bounds");
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, fapl);
  // A file written without the latest format (another program's, or an old one) refuses SWMR.
  if (f < 0) f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  return Handle(check(f, "open the file"), H5Fclose);
}

bool has_attribute(hid_t object, const char* name) { return H5Aexists(object, name) > 0; }

template <class T>
T number_attribute(hid_t object, const char* name, hid_t mem_type, T fallback) {
  if (!has_attribute(object, name)) return fallback;
  Handle a(check(H5Aopen(object, name, H5P_DEFAULT), name), H5Aclose);
  T v{};
  h5::check_status(H5Aread(a, mem_type, &v), name);
  return v;
}

template <class T>
std::vector<T> read_vector(hid_t file, const char* name, hid_t mem_type) {
  Handle d(check(H5Dopen2(file, name, H5P_DEFAULT), name), H5Dclose);
  H5Drefresh(d);
  Handle space(check(H5Dget_space(d), name), H5Sclose);
  hsize_t dims[2] = {0, 0};
  const int rank = H5Sget_simple_extent_dims(space, dims, nullptr);
  if (rank != 1) throw std::runtime_error(std::string(name) + " is not 1-D");
  std::vector<T> v(dims[0]);
  if (!v.empty()) h5::check_status(H5Dread(d, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), name);
  return v;
}

}  // namespace

RunFileInfo read_run_file(const fs::path& path, double target_z) {
  RunFileInfo info;
  std::error_code ec;
  if (!fs::exists(path, ec)) return info;
  Handle file;
  try {
    file = open_reader(path);
  } catch (const std::exception&) {
    info.status = "unreadable";
    return info;
  }
  std::string schema;
  try {
    schema = h5::get_string_attribute(file, "schema");
  } catch (const std::exception&) {
  }
  if (schema != kRunSchema)
    fail_input(path.string(), "is not a lightplan run file (schema '" + schema + "', expected '" + kRunSchema + "')");
  const auto version = number_attribute<std::int64_t>(file, "schema_version", H5T_NATIVE_INT64, -1);
  if (version < 1 || version > kRunSchemaVersion)
    fail_input(path.string(), "schema_version " + std::to_string(version) + ": this lightplan reads versions 1 to " +
                                  std::to_string(kRunSchemaVersion));
  try {
    info.status = h5::get_string_attribute(file, "status");
    info.stop_reason = h5::get_string_attribute(file, "stop_reason");
    info.iterations = number_attribute<std::int64_t>(file, "iterations", H5T_NATIVE_INT64, -1);
    info.evaluations = number_attribute<std::int64_t>(file, "evaluations", H5T_NATIVE_INT64, -1);
    info.z_final = number_attribute<double>(file, "z_final", H5T_NATIVE_DOUBLE, NAN);
    info.wall_s = number_attribute<double>(file, "wall_s", H5T_NATIVE_DOUBLE, NAN);
    // A layered run's root holds the layers' aggregates but no curve of its own.
    if (target_z > 0 && H5Lexists(file, "iterations", H5P_DEFAULT) > 0) {
      const auto z = read_vector<double>(file, "/iterations/z_reference", H5T_NATIVE_DOUBLE);
      const auto evals = read_vector<std::int64_t>(file, "/iterations/evaluations", H5T_NATIVE_INT64);
      for (std::size_t i = 0; i < std::min(z.size(), evals.size()); ++i)
        if (z[i] <= target_z) {
          info.evaluations_to_target = evals[i];
          break;
        }
    }
  } catch (const std::exception&) {
    info.status = "unreadable";
  }
  return info;
}

RunFileInfo read_animation_file(const fs::path& path) {
  RunFileInfo info;
  std::error_code ec;
  if (!fs::exists(path, ec)) return info;
  try {
    Handle file = open_reader(path);
    Handle g(check(H5Gopen2(file, "/animation", H5P_DEFAULT), "/animation"), H5Gclose);
    const auto z = read_vector<double>(file, "/animation/z_frame", H5T_NATIVE_DOUBLE);
    const int stopped = number_attribute<std::int32_t>(g, "stopped", H5T_NATIVE_INT32, 1);
    info.z_static = number_attribute<double>(g, "z_static", H5T_NATIVE_DOUBLE, NAN);
    info.frames = static_cast<std::int64_t>(z.size());
    if (!z.empty()) {
      info.z_mean = std::accumulate(z.begin(), z.end(), 0.0) / static_cast<double>(z.size());
      info.z_worst = *std::max_element(z.begin(), z.end());
    }
    info.z_final = info.z_mean;
    info.status = stopped ? "stopped" : "done";
  } catch (const std::exception&) {
    info.status = "unreadable";
  }
  return info;
}

}  // namespace lp
