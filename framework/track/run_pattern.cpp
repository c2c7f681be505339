#include "framework/track/run_pattern.h"

#include <hdf5.h>

#include <vector>

#include "framework/core/error.h"
#include "framework/core/json_reader.h"
#include "framework/track/hdf5_recorder.h"
#include "framework/track/hdf5_util.h"

namespace lp {

namespace fs = std::filesystem;
using h5::Handle;

namespace {

bool has_attribute(hid_t obj, const char* name) { return H5Aexists(obj, name) > 0; }

std::int64_t int_attribute(hid_t obj, const char* name, const std::string& where) {
  if (!has_attribute(obj, name)) fail_input(where, std::string("attribute '") + name + "' is missing");
  Handle a(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
  Handle t(H5Aget_type(a), H5Tclose);
  Handle s(H5Aget_space(a), H5Sclose);
  std::int64_t v = 0;
  if (a < 0 || H5Tget_class(t) != H5T_INTEGER || H5Sget_simple_extent_npoints(s) != 1 ||
      H5Aread(a, H5T_NATIVE_INT64, &v) < 0)
    fail_input(where, std::string("attribute '") + name + "' is not one integer");
  return v;
}

std::string string_attribute(hid_t obj, const char* name, const std::string& where) {
  if (!has_attribute(obj, name)) fail_input(where, std::string("attribute '") + name + "' is missing");
  Handle a(H5Aopen(obj, name, H5P_DEFAULT), H5Aclose);
  Handle t(H5Aget_type(a), H5Tclose);
  if (a < 0 || H5Tget_class(t) != H5T_STRING || !H5Tis_variable_str(t))
    fail_input(where, std::string("attribute '") + name + "' is not a string");
  try {
    return h5::get_string_attribute(obj, name);
  } catch (const std::exception&) {
    fail_input(where, std::string("attribute '") + name + "' cannot be read");
  }
}

}  // namespace

Pattern load_run_pattern(const fs::path& path, const PatternLimits& limits) {
  const std::string src = path.string();
  std::error_code ec;
  if (!fs::exists(path, ec)) fail_input(src, "no such file");
  if (!fs::is_regular_file(path, ec)) fail_input(src, "is not a regular file");
  H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr);  // errors are ours to report, on one line
  if (H5Fis_hdf5(path.c_str()) <= 0) fail_input(src, "is not an HDF5 file (expected an optimizer run file)");
  // SWMR read: a run still being written (or killed while it was) opens too, and says so below.
  Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, H5P_DEFAULT), H5Fclose);
  if (file < 0) file = Handle(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), H5Fclose);
  if (file < 0) fail_input(src, "cannot be opened as HDF5");

  if (!has_attribute(file, "schema") || string_attribute(file, "schema", src) != kRunSchema)
    fail_input(src, std::string("is not a lightplan run file (root attribute schema is not \"") + kRunSchema + "\")");
  // Version 2 only added datasets (docs/run-file-format.md), so every version up to ours reads.
  if (const auto v = int_attribute(file, "schema_version", src); v < 1 || v > kRunSchemaVersion)
    fail_input(src, "run-file schema_version " + std::to_string(v) + ", this lightplan reads 1 to " +
                        std::to_string(kRunSchemaVersion));
  const std::string status = has_attribute(file, "status") ? string_attribute(file, "status", src) : "";

  const std::string pg_where = src + ": /pattern";
  if (H5Lexists(file, "pattern", H5P_DEFAULT) <= 0) fail_input(src, "has no /pattern group");
  Handle pg(H5Gopen2(file, "pattern", H5P_DEFAULT), H5Gclose);
  if (pg < 0) fail_input(pg_where, "is not a group");
  const std::int64_t width = int_attribute(pg, "width", pg_where), height = int_attribute(pg, "height", pg_where);
  const Json shapes = parse_json_text(string_attribute(pg, "shapes", pg_where), pg_where + " attribute shapes");

  const std::string where = src + ": /pattern/final";
  if (H5Lexists(pg, "final", H5P_DEFAULT) <= 0) fail_input(where, "is missing");
  Handle ds(H5Dopen2(pg, "final", H5P_DEFAULT), H5Dclose);
  if (ds < 0) fail_input(where, "is not a dataset");
  Handle space(H5Dget_space(ds), H5Sclose);
  hsize_t rows = 0;
  if (H5Sget_simple_extent_ndims(space) != 1 || H5Sget_simple_extent_dims(space, &rows, nullptr) != 1)
    fail_input(where, "is not a 1-D table");
  if (rows == 0 && status != "done" && status != "stopped")
    fail_input(where, "is empty: the run's status is '" + status + "' (the final pattern is written when a run ends)");
  if (rows > limits.max_instances)
    fail_input(where, std::to_string(rows) + " instances exceed the limit of " + std::to_string(limits.max_instances));
  // HDF5 converts compounds member by member, by name, and leaves members the file lacks
  // untouched: check every one is there before reading.
  Handle ftype(H5Dget_type(ds), H5Tclose);
  if (H5Tget_class(ftype) != H5T_COMPOUND) fail_input(where, "is not a table of instance rows");
  for (const char* m : {"x", "y", "scale", "rotation", "shape", "color"})
    if (H5Tget_member_index(ftype, m) < 0) fail_input(where, std::string("rows have no '") + m + "' field");
  std::vector<h5::InstanceRow> data(rows);
  Handle mtype = h5::instance_row_type();
  if (rows > 0 && H5Dread(ds, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0)
    fail_input(where, "rows cannot be read as x, y, scale (float64), rotation (float64[3]), shape (int32), color (float32[3])");

  Json doc = {{"width", width}, {"height", height}, {"shapes", shapes}, {"instances", Json::array()}};
  auto& list = doc["instances"];
  for (const auto& r : data)
    list.push_back({{"x", r.x}, {"y", r.y}, {"scale", r.scale},
                    {"rotation", {r.rotation[0], r.rotation[1], r.rotation[2]}}, {"shape", r.shape},
                    {"color", {r.color[0], r.color[1], r.color[2]}}});
  return pattern_from_json(doc, where, fs::absolute(path).parent_path(), limits);
}

}  // namespace lp
