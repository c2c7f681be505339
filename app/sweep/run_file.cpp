#include "app/sweep/run_file.h"

#include <hdf5.h>

#include <algorithm>
#include <numeric>
#include <stdexcept>
#include <vector>

#include "framework/core/error.h"
#include "framework/track/hdf5_recorder.h"
#include "framework/track/hdf5_read.h"
#include "framework/track/hdf5_util.h"

namespace lp {

namespace fs = std::filesystem;
using h5::check;
using h5::Handle;
using h5::number_attribute;
using h5::open_reader;
using h5::read_vector;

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
      const auto z = h5::read_iteration_column(file, "", "z_reference");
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
