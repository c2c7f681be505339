// The run file's creation: every group, dataset and attribute a run will write, made before the
// switch to SWMR (which forbids creating any later), then the switch itself.
#include "framework/track/hdf5_recorder.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "framework/core/error.h"
#include "framework/core/json_reader.h"
#include "framework/pattern/pattern_ids.h"
#include "framework/track/hdf5_util.h"
#include "framework/track/run_metadata.h"
#include "lightplan/build_info.h"

namespace lp {

namespace {

using h5::check;
using h5::check_status;
using h5::Handle;

Handle group(hid_t file, const char* name) {
  return Handle(check(H5Gcreate2(file, name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT), name), H5Gclose);
}

// Names a strategy may give its extra columns and logs: they become dataset names.
void check_name(const std::string& name, const char* what) {
  static const char* const taken[] = {
      "z_candidates",    "z_min",  "z_max",    "z_reference", "z_candidates_sum", "z_min_sum", "z_max_sum",
      "z_reference_sum", "wall_s", "accepted", "instances",   "evaluations",      "stage",     "candidate_iteration",
      "committed"};
  bool ok = !name.empty() && name.find('/') == std::string::npos && name != "." && name != "..";
  for (const char* t : taken) ok = ok && name != t;
  // An extra column lives beside /iterations/iteration; a log (ceres' "iteration") does not.
  ok = ok && !(std::string(what) == "column" && name == "iteration");
  if (!ok) throw std::logic_error(std::string("run file: bad ") + what + " name '" + name + "'");
}

}  // namespace

std::string Hdf5Recorder::stage_group(std::size_t k) { return "/stages/" + std::to_string(k); }

void write_run_start_attributes(std::int64_t object, const RunMetadata& meta, int schema_version) {
  const hid_t f = static_cast<hid_t>(object);
  h5::set_string_attribute(f, "schema", kRunSchema);
  h5::set_int_attribute(f, "schema_version", schema_version);
  h5::set_string_attribute(f, "run_id", meta.run_id);
  h5::set_uint_attribute(f, "seed", meta.seed);
  h5::set_string_attribute(f, "config", meta.config_json);
  h5::set_string_attribute(f, "git_commit", build::git_commit);
  h5::set_int_attribute(f, "git_dirty", build::git_dirty);
  h5::set_string_attribute(f, "lightplan_version", build::version);
  h5::set_string_attribute(f, "library_versions", library_versions());
  h5::set_string_attribute(f, "host", meta.host);
  h5::set_int_attribute(f, "threads", meta.threads);
  h5::set_string_attribute(f, "objective", meta.objective);
  h5::set_double_attribute(f, "z_lower_bound", meta.z_lower_bound);
  // What readers divide z by and call it (docs/run-file-format.md); a file without these means
  // z_lower_bound, as z_LB.
  h5::set_double_attribute(f, "quality_reference", meta.reference.value);
  h5::set_string_attribute(f, "quality_reference_label", meta.reference.label);
  h5::set_int_attribute(f, "quality_reference_proven", meta.reference.proven ? 1 : 0);
  h5::set_double_attribute(f, "quality_reference_seconds", meta.reference_seconds);
  h5::set_string_attribute(f, "start_time", meta.start_time);
  h5::set_string_attribute(f, "end_time", "");
  h5::set_string_attribute(f, "status", "running");
  h5::set_string_attribute(f, "stop_reason", "");
}

Hdf5Recorder::Hdf5Recorder(const std::filesystem::path& path, const RunMetadata& meta, const TrackOptions& track,
                           const ShapeSet* shapes, const std::string& group_path)
    : path_(path), prefix_(group_path), track_(track), candidates_(meta.candidates), layout_(meta.layout),
      cap_(track, meta.candidates, meta.z_divisor > 0.0 && std::isfinite(meta.z_divisor)), shapes_(shapes) {
  if (meta.z_divisor > 0.0 && std::isfinite(meta.z_divisor)) z_divisor_ = meta.z_divisor;
  if (shapes_ && track.reference_images > 0 && track.pattern_every > 0 && meta.width > 0 && meta.height > 0) {
    image_factor_ = std::min(1.0, static_cast<double>(track.reference_images) / std::max(meta.width, meta.height));
    image_width_ = std::max(1, static_cast<int>(std::lround(meta.width * image_factor_)));
    image_height_ = std::max(1, static_cast<int>(std::lround(meta.height * image_factor_)));
  }
  if (layout_.stages.empty()) layout_.stages.push_back({meta.strategy, "", {}});
  for (const auto& c : layout_.columns) check_name(c, "column");
  for (const auto& st : layout_.stages)
    for (const auto& lg : st.logs) {
      check_name(lg.name, "log");
      for (const auto& c : lg.columns) check_name(c, "log column");
    }
  // A file that cannot be created or grown (a full disk, a read-only folder, a size limit) is
  // an output error naming the run file, not an internal one. Whatever was at `path` before
  // (a dangling symbolic link the exclusive create refused) is not ours to remove.
  std::error_code ec;
  const bool was_there = std::filesystem::symlink_status(path, ec).type() != std::filesystem::file_type::not_found;
  try {
    file_ = create_file(meta);
  } catch (const std::runtime_error& e) {
    if (prefix_.empty() && !was_there) std::filesystem::remove(path, ec);  // a run file that never began holds nothing
    fail_output(path.string(), e.what());
  }
  haddr_t eoa = 0;
  if (H5Fget_eoa(static_cast<hid_t>(file_), &eoa) >= 0)
    cap_.begin(static_cast<double>(eoa) - base_bytes_, reference_row_bytes_);
  // The writer thread owns the file from here on; it closes it when the run ends.
  writer_ = std::thread([this] { writer_loop(); });
}

// /iterations: every table shuffled and deflated, and the committed-rows counter.
void Hdf5Recorder::create_iteration_tables(std::int64_t run_group, int K) {
  const hid_t run = static_cast<hid_t>(run_group);
  // In chunks of 1,024 rows: the writer adds rows a whole
  // chunk at a time, but each flush writes the partial last chunk, which the next rewrites
  // whole at a new place (freed space is never reused): small chunks keep that copy small.
  constexpr std::int64_t kRows = kTableChunkRows;
  const hid_t z_type = z_divisor_ > 0.0 ? H5T_STD_I64LE : H5T_IEEE_F64LE;
  Handle it = group(run, "iterations");
  h5::create_table(it, z_name("z_candidates").c_str(), z_type, K, std::max<std::int64_t>(1, kRows / K), true);
  h5::create_table(it, "candidate_iteration", H5T_STD_I64LE, 0, kRows, true);
  h5::create_table(it, "iteration", H5T_STD_I64LE, 0, kRows, true);
  for (const char* name : {"z_min", "z_max", "z_reference"}) {
    // With one candidate z_max is z_min, row for row: one table under both names.
    if (K == 1 && std::string(name) == "z_max")
      check_status(H5Lcreate_hard(it, z_name("z_min").c_str(), it, z_name("z_max").c_str(), H5P_DEFAULT, H5P_DEFAULT),
                   "link z_max to z_min");
    else h5::create_table(it, z_name(name).c_str(), z_type, 0, kRows, true);
  }
  h5::create_table(it, "wall_s", H5T_IEEE_F64LE, 0, kRows, true);
  h5::create_table(it, "accepted", H5T_STD_U8LE, 0, kRows, true);
  h5::create_table(it, "instances", H5T_STD_I32LE, 0, kRows, true);
  h5::create_table(it, "evaluations", H5T_STD_I64LE, 0, kRows, true);
  h5::create_table(it, "stage", H5T_STD_I32LE, 0, kRows, true);
  for (const auto& c : layout_.columns) h5::create_table(it, c.c_str(), H5T_IEEE_F64LE, 0, kRows, true);
  // {rows of every per-iteration table, rows of z_candidates and candidate_iteration}, written
  // after each flush: what a reader of a killed (or live) file takes.
  h5::create_counter(it, "committed", 2);
}

std::int64_t Hdf5Recorder::create_file(const RunMetadata& meta) {
  h5::silence_errors();
  Handle fapl = h5::latest_format_access();
  Handle fcpl = h5::no_reuse_creation();
  Handle file = prefix_.empty()
                    ? Handle(check(H5Fcreate(path_.c_str(), H5F_ACC_EXCL, fcpl, fapl), "create the run file"), H5Fclose)
                    : Handle(check(H5Fopen(path_.c_str(), H5F_ACC_RDWR, fapl), "open the layered run file"), H5Fclose);
  // SWMR forbids creating objects once it is on, so a layer's whole tree is made here, after the
  // previous layer's writer closed the file and before this one switches it to SWMR again.
  // The cap is of this run's growth: a layer's file already holds the layers before it.
  haddr_t before = 0;
  if (!prefix_.empty() && H5Fget_eoa(file, &before) >= 0) base_bytes_ = static_cast<double>(before);
  Handle base;
  if (!prefix_.empty()) {
    const std::string parent = prefix_.substr(0, prefix_.rfind('/'));
    if (!parent.empty() && H5Lexists(file, parent.c_str(), H5P_DEFAULT) <= 0) base = group(file, parent.c_str());
    base = group(file, prefix_.c_str());
  }
  const hid_t f = prefix_.empty() ? static_cast<hid_t>(file) : static_cast<hid_t>(base);
  write_run_start_attributes(f, meta, kFlatRunSchemaVersion);
  if (!meta.layer_name.empty()) h5::set_string_attribute(f, "name", meta.layer_name);
  h5::set_string_attribute(f, "strategy", meta.strategy);
  h5::set_int_attribute(f, "candidates", meta.candidates);
  h5::set_string_attribute(f, "guide_path", meta.guide_path);
  h5::set_string_attribute(f, "guide_sha1", meta.guide_sha1);

  const int K = std::max(1, meta.candidates);
  if (z_divisor_ > 0.0) h5::set_double_attribute(f, "z_divisor", z_divisor_);
  create_iteration_tables(f, K);
  {
    Handle sg = group(f, "stages");
    h5::set_int_attribute(sg, "count", static_cast<std::int64_t>(layout_.stages.size()));
    h5::create_table(sg, "first_iteration", H5T_STD_I64LE, 0, 64);
    for (std::size_t k = 0; k < layout_.stages.size(); ++k) {
      const StageSpec& st = layout_.stages[k];
      Handle one = group(f, stage_group(k).c_str() + 1);  // relative to the run group
      h5::set_string_attribute(one, "type", st.type);
      h5::set_string_attribute(one, "options", st.options_json);
      for (const auto& lg : st.logs) {
        Handle lgroup = group(one, lg.name.c_str());
        for (const auto& c : lg.columns) h5::create_table(lgroup, c.c_str(), H5T_IEEE_F64LE, 0, 256);
      }
    }
  }
  with_ids_ = meta.has_ids;
  Handle rows = h5::instance_row_type(with_ids_);
  Handle packed(check(H5Tcopy(rows), "copy the instance type"), H5Tclose);
  check_status(H5Tpack(packed), "pack the instance type");
  reference_row_bytes_ = static_cast<double>(H5Tget_size(packed));
  {
    Handle pg = group(f, "pattern");
    h5::set_int_attribute(pg, "width", meta.width);
    h5::set_int_attribute(pg, "height", meta.height);
    h5::set_string_attribute(pg, "shapes", Json(meta.shapes).dump());
    if (!meta.groups.empty()) h5::set_string_attribute(pg, "groups", motion_groups_to_json(meta.groups).dump());
    h5::create_table(pg, "final", packed, 0, RunFileCap::kFinalChunkRows);  // as closing_bytes counts it
  }
  {
    Handle rg = group(f, "references");
    // Chunked as the cap prices them (RunFileCap::Snapshot).
    h5::create_table(rg, "instances", packed, 0, RunFileCap::kReferenceChunkRows);
    for (const char* name : {"iteration", "first", "count"})
      h5::create_table(rg, name, H5T_STD_I64LE, 0, RunFileCap::kReferenceIndexRows);
    if (image_width_ > 0) {
      const hsize_t dims[3] = {0, hsize_t(image_height_), hsize_t(image_width_)};
      const hsize_t max[3] = {H5S_UNLIMITED, dims[1], dims[2]}, chunk[3] = {1, dims[1], dims[2]};
      Handle space(check(H5Screate_simple(3, dims, max), "images space"), H5Sclose);
      Handle dcpl(check(H5Pcreate(H5P_DATASET_CREATE), "images properties"), H5Pclose);
      check_status(H5Pset_chunk(dcpl, 3, chunk), "chunk the images");
      Handle d(check(H5Dcreate2(rg, "images", H5T_STD_U8LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT), "images"),
               H5Dclose);
    }
  }
  base = Handle();
  check_status(H5Fflush(file, H5F_SCOPE_GLOBAL), "flush the new run file");
  check_status(H5Fstart_swmr_write(file), "switch the run file to SWMR writing");
  return file.release();
}

}  // namespace lp
