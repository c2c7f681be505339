#include "app/sweep/sweep_index.h"

#include <fcntl.h>
#include <hdf5.h>
#include <sys/file.h>
#include <unistd.h>

#include <stdexcept>

#include "framework/core/error.h"
#include "framework/core/output_file.h"
#include "framework/track/hdf5_util.h"
#include "framework/track/hdf5_read.h"
#include "framework/track/run_metadata.h"

namespace lp {

namespace fs = std::filesystem;
using h5::check;
using h5::check_status;
using h5::Handle;

namespace {

// Held while the index is rebuilt, so two rebuilders never interleave (the last to take it
// reads every run that had finished when it started).
class FileLock {
 public:
  explicit FileLock(const fs::path& path) : fd_(::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644)) {
    if (fd_ < 0) throw std::runtime_error(path.string() + ": cannot open the lock file");
    while (::flock(fd_, LOCK_EX) != 0) {
    }
  }
  ~FileLock() { ::close(fd_); }
  FileLock(const FileLock&) = delete;
  FileLock& operator=(const FileLock&) = delete;

 private:
  int fd_;
};

void strings(hid_t g, const char* name, const std::vector<std::string>& values) {
  Handle type = h5::vl_string_type();
  const hsize_t n = values.size();
  Handle space(check(H5Screate_simple(1, &n, nullptr), name), H5Sclose);
  Handle d(check(H5Dcreate2(g, name, type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), name), H5Dclose);
  std::vector<const char*> p;
  for (const auto& v : values) p.push_back(v.c_str());
  if (n > 0) check_status(H5Dwrite(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data()), name);
}

template <class T>
void numbers(hid_t g, const char* name, hid_t file_type, hid_t mem_type, const std::vector<T>& values) {
  const hsize_t n = values.size();
  Handle space(check(H5Screate_simple(1, &n, nullptr), name), H5Sclose);
  Handle d(check(H5Dcreate2(g, name, file_type, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), name), H5Dclose);
  if (n > 0) check_status(H5Dwrite(d, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), name);
}

void write_file(const fs::path& path, const Experiment& e, const Plan& plan, const std::vector<IndexRow>& rows) {
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);
  Handle file(check(H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT), "create the index"), H5Fclose);
  int finished = 0;
  for (const auto& r : rows) finished += r.info.finished() ? 1 : 0;
  Json skipped = Json::array();
  for (const auto& s : plan.skipped) skipped.push_back({{"point", s.point}, {"reason", s.reason}});
  h5::set_string_attribute(file, "schema", kSweepSchema);
  h5::set_int_attribute(file, "schema_version", kSweepSchemaVersion);
  h5::set_string_attribute(file, "name", e.name);
  h5::set_string_attribute(file, "kind", e.kind == ExperimentKind::Optimize ? "optimize" : "animate");
  h5::set_string_attribute(file, "experiment", e.document.dump());
  h5::set_string_attribute(file, "experiment_path", e.path.string());
  h5::set_double_attribute(file, "target_z", e.target_z);
  h5::set_int_attribute(file, "planned", static_cast<std::int64_t>(rows.size()));
  h5::set_int_attribute(file, "finished", finished);
  h5::set_string_attribute(file, "skipped", skipped.dump());
  h5::set_string_attribute(file, "updated", utc_now_iso8601());

  Handle g(check(H5Gcreate2(file, "summary", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "summary"), H5Gclose);
  std::vector<std::string> ids, points, status, files;
  std::vector<std::uint64_t> seeds;
  std::vector<double> z_final, wall, z_static, z_mean, z_worst;
  std::vector<std::int64_t> evals, iters, to_target, frames;
  for (const auto& r : rows) {
    ids.push_back(r.run->id);
    points.push_back(r.run->point.dump());
    status.push_back(r.info.status);
    files.push_back(r.file);
    seeds.push_back(r.run->seed);
    z_final.push_back(r.info.z_final);
    wall.push_back(r.info.wall_s);
    z_static.push_back(r.info.z_static);
    z_mean.push_back(r.info.z_mean);
    z_worst.push_back(r.info.z_worst);
    evals.push_back(r.info.evaluations);
    iters.push_back(r.info.iterations);
    to_target.push_back(r.info.evaluations_to_target);
    frames.push_back(r.info.frames);
  }
  strings(g, "id", ids);
  strings(g, "point", points);
  strings(g, "status", status);
  strings(g, "file", files);
  numbers(g, "seed", H5T_STD_U64LE, H5T_NATIVE_UINT64, seeds);
  for (auto [name, v] : {std::pair{"z_final", &z_final},
                         {"wall_s", &wall},
                         {"z_static", &z_static},
                         {"z_mean", &z_mean},
                         {"z_worst", &z_worst}})
    numbers(g, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, *v);
  for (auto [name, v] : {std::pair{"evaluations", &evals},
                         {"iterations", &iters},
                         {"evaluations_to_target", &to_target},
                         {"frames", &frames}})
    numbers(g, name, H5T_STD_I64LE, H5T_NATIVE_INT64, *v);

  Handle links(check(H5Gcreate2(file, "runs", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), "runs"), H5Gclose);
  for (const auto& r : rows)
    if (r.info.status != "pending")
      check_status(H5Lcreate_external(r.file.c_str(), "/", links, r.run->id.c_str(), H5P_DEFAULT, H5P_DEFAULT),
                   "link a run file");
}

}  // namespace

std::string run_output(const Experiment& e, const PlannedRun& run) {
  return e.kind == ExperimentKind::Optimize ? "runs/" + run.id + ".h5" : "runs/" + run.id + "/animation.h5";
}

std::vector<IndexRow> rebuild_index(const fs::path& dir, const Experiment& e, const Plan& plan) {
  FileLock lock(dir / "index.lock");
  std::vector<IndexRow> rows;
  for (const auto& run : plan.runs) {
    IndexRow row{&run, run_output(e, run), {}};
    row.info = e.kind == ExperimentKind::Optimize ? read_run_file(dir / row.file, e.target_z)
                                                  : read_animation_file(dir / row.file);
    rows.push_back(std::move(row));
  }
  OutputFile out(dir / "index.h5");
  write_file(out.temp_path(), e, plan, rows);
  out.commit();
  return rows;
}

void check_index(const fs::path& index) {
  std::error_code ec;
  if (!fs::is_regular_file(index, ec)) fail_input(index.string(), "no such index (run the sweep first)");
  Handle file = h5::open_reader(index, "", h5::ExternalLinks::BelowItsFolder);  // its runs, by design
  std::string schema;
  try {
    schema = h5::get_string_attribute(file, "schema");
  } catch (const std::exception&) {
  }
  if (schema != kSweepSchema) fail_input(index.string(), "is not a lightplan sweep index (schema '" + schema + "')");
  std::int64_t version = -1;
  if (H5Aexists(file, "schema_version") > 0) {
    Handle a(check(H5Aopen(file, "schema_version", H5P_DEFAULT), "schema_version"), H5Aclose);
    check_status(H5Aread(a, H5T_NATIVE_INT64, &version), "schema_version");
  }
  if (version != kSweepSchemaVersion)
    fail_input(index.string(), "schema_version " + std::to_string(version) + ": this lightplan reads version " +
                                   std::to_string(kSweepSchemaVersion));
  auto read_strings = [&](const char* name) {
    Handle d(check(H5Dopen2(file, name, H5P_DEFAULT), name), H5Dclose);
    Handle space(check(H5Dget_space(d), name), H5Sclose);
    const auto n = static_cast<std::size_t>(H5Sget_simple_extent_npoints(space));
    std::vector<char*> p(n, nullptr);
    Handle type = h5::vl_string_type();
    if (n > 0) check_status(H5Dread(d, type, H5S_ALL, H5S_ALL, H5P_DEFAULT, p.data()), name);
    std::vector<std::string> out;
    for (char* s : p) out.emplace_back(s ? s : "");
    if (n > 0) H5Dvlen_reclaim(type, space, H5P_DEFAULT, p.data());
    return out;
  };
  std::vector<std::string> ids, status, files;
  try {
    ids = read_strings("/summary/id");
    status = read_strings("/summary/status");
    files = read_strings("/summary/file");
  } catch (const std::exception& e) {
    fail_input(index.string(), std::string("is not a whole sweep index (") + e.what() + ")");
  }
  for (std::size_t i = 0; i < ids.size() && i < files.size() && i < status.size(); ++i)
    if (status[i] == "done" && !fs::exists(index.parent_path() / files[i], ec))
      fail_input(index.string(), ids[i] + " names " + files[i] + ", which is missing (rerun the sweep to redo it)");
}

}  // namespace lp
