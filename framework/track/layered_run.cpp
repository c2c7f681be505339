#include "framework/track/layered_run.h"

#include <hdf5.h>

#include "framework/core/error.h"
#include "framework/core/json_reader.h"
#include "framework/track/hdf5_util.h"
#include "framework/track/run_metadata.h"

namespace lp {

using h5::check;
using h5::check_status;
using h5::Handle;

namespace {
void create_root(const std::filesystem::path& path, const RunMetadata& meta,
                 const std::vector<std::string>& layer_names);
void finish_root(const std::filesystem::path& path, const std::string& status, const std::string& reason,
                 const std::vector<RunSummary>& summaries);
}  // namespace

void create_layered_run(const std::filesystem::path& path, const RunMetadata& meta,
                        const std::vector<std::string>& layer_names) {
  try {
    create_root(path, meta, layer_names);
  } catch (const std::runtime_error& e) {
    std::error_code ec;
    std::filesystem::remove(path, ec);  // a scene that never began holds nothing
    fail_output(path.string(), e.what());
  }
}

void finish_layered_run(const std::filesystem::path& path, const std::string& status, const std::string& reason,
                        const std::vector<RunSummary>& summaries) {
  try {
    finish_root(path, status, reason, summaries);
  } catch (const std::runtime_error& e) {
    fail_output(path.string(), e.what());
  }
}

namespace {

void create_root(const std::filesystem::path& path, const RunMetadata& meta,
                 const std::vector<std::string>& layer_names) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  Handle fapl = h5::latest_format_access();
  Handle fcpl = h5::no_reuse_creation();  // its layers' recorders rewrite compressed chunks
  Handle file(check(H5Fcreate(path.c_str(), H5F_ACC_EXCL, fcpl, fapl), "create the run file"), H5Fclose);
  write_run_start_attributes(file, meta, kRunSchemaVersion);
  h5::set_int_attribute(file, "layers", static_cast<std::int64_t>(layer_names.size()));
  h5::set_string_attribute(file, "layer_names", Json(layer_names).dump());
  check_status(H5Fflush(file, H5F_SCOPE_GLOBAL), "flush the new run file");
}

void finish_root(const std::filesystem::path& path, const std::string& status, const std::string& reason,
                 const std::vector<RunSummary>& summaries) {
  Handle fapl = h5::latest_format_access();
  Handle file(check(H5Fopen(path.c_str(), H5F_ACC_RDWR, fapl), "reopen the run file to close it"), H5Fclose);
  h5::set_string_attribute(file, "status", status);
  h5::set_string_attribute(file, "stop_reason", reason);
  h5::set_string_attribute(file, "end_time", utc_now_iso8601());
  if (!summaries.empty()) {
    std::int64_t iterations = 0, evaluations = 0, accepted = 0;
    double z_initial = 0.0, z_final = 0.0, wall = 0.0;
    for (const auto& s : summaries) {
      iterations += s.iterations;
      evaluations += s.evaluations;
      accepted += s.accepted;
      z_initial += s.z_initial;
      z_final += s.z_final;
      wall += s.wall_s;
    }
    const double n = static_cast<double>(summaries.size());
    h5::set_int_attribute(file, "iterations", iterations);
    h5::set_int_attribute(file, "evaluations", evaluations);
    h5::set_int_attribute(file, "accepted", accepted);
    h5::set_double_attribute(file, "z_initial", z_initial / n);
    h5::set_double_attribute(file, "z_final", z_final / n);
    h5::set_double_attribute(file, "wall_s", wall);
  }
  check_status(H5Fflush(file, H5F_SCOPE_GLOBAL), "flush the run file");
}

}  // namespace

}  // namespace lp
