#include "framework/track/run_pattern.h"

#include <hdf5.h>

#include <vector>

#include "framework/core/error.h"
#include "framework/core/input_file.h"
#include "framework/core/json_reader.h"
#include "framework/core/scene_layers.h"
#include "framework/pattern/pattern_ids.h"
#include "framework/track/hdf5_read.h"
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

namespace {

// Every layer's name as the scene planned them (root attribute layer_names), "layer<k>" where
// the file does not say.
std::vector<std::string> planned_layer_names(hid_t file, const std::string& src, std::size_t n) {
  std::vector<std::string> names;
  if (has_attribute(file, "layer_names")) {
    const Json j = parse_json_text(string_attribute(file, "layer_names", src), src + ": attribute layer_names");
    if (j.is_array())
      for (const Json& v : j) names.push_back(v.is_string() ? v.get<std::string>() : "");
  }
  names.resize(n);
  for (std::size_t k = 0; k < n; ++k)
    if (names[k].empty()) names[k] = "layer" + std::to_string(k);
  return names;
}

struct OpenRun {
  Handle file;
  std::string src;
  std::vector<std::string> names;    // layer names; empty for a flat run
  std::vector<std::string> missing;  // layers that never began (only when `tolerant`)
};

// `tolerant`: layers the run never began (it was stopped or killed first) are listed in
// `missing` instead of failing.
OpenRun open_run(const fs::path& path, bool tolerant = false) {
  OpenRun run;
  run.src = path.string();
  const std::string& src = run.src;
  check_input_file(path, "a run file");
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) fail_input(src, "is not a regular file");
  h5::silence_errors();  // errors are ours to report, on one line
  if (H5Fis_hdf5(path.c_str()) <= 0) fail_input(src, "is not an HDF5 file (expected an optimizer run file)");
  // SWMR read: a run still being written (or killed while it was) opens too, and says so below.
  Handle file = h5::open_reader(path, src);

  if (!has_attribute(file, "schema") || string_attribute(file, "schema", src) != kRunSchema)
    fail_input(src, std::string("is not a lightplan run file (root attribute schema is not \"") + kRunSchema + "\")");
  // Versions 2 and 3 only added datasets and groups (docs/run-file-format.md), so every version
  // up to ours reads.
  if (const auto v = int_attribute(file, "schema_version", src); v < 1 || v > kRunSchemaVersion)
    fail_input(src, "run-file schema_version " + std::to_string(v) + ", this lightplan reads 1 to " +
                        std::to_string(kRunSchemaVersion));
  if (has_attribute(file, "layers")) {
    const std::int64_t n = int_attribute(file, "layers", src);
    if (n < 1 || n > kMaxLayers)
      fail_input(
          src, "root attribute layers = " + std::to_string(n) + ": must be in [1, " + std::to_string(kMaxLayers) + "]");
    for (std::int64_t k = 0; k < n; ++k) {
      const std::string g = "layers/" + std::to_string(k);
      if (H5Lexists(file, "layers", H5P_DEFAULT) <= 0 || H5Lexists(file, g.c_str(), H5P_DEFAULT) <= 0) {
        if (!tolerant) fail_input(src, "/" + g + " is missing (the run was stopped or killed before this layer began)");
        run.missing = planned_layer_names(file, src, static_cast<std::size_t>(n));
        run.missing.erase(run.missing.begin(), run.missing.begin() + k);
        break;
      }
      Handle lg(H5Gopen2(file, g.c_str(), H5P_DEFAULT), H5Gclose);
      if (lg < 0) fail_input(src + ": /" + g, "is not a group");
      run.names.push_back(string_attribute(lg, "name", src + ": /" + g));
    }
  }
  run.file = std::move(file);
  return run;
}

// The final pattern of one run group: the file's root for a flat run, /layers/<k> for a layer.
RunLayer read_layer(hid_t base, const std::string& src, const std::string& prefix, const fs::path& path,
                    const PatternLimits& limits) {
  RunLayer layer;
  const std::string status = has_attribute(base, "status") ? string_attribute(base, "status", src + prefix) : "";
  if (has_attribute(base, "guide_path")) layer.guide_path = string_attribute(base, "guide_path", src + prefix);
  if (has_attribute(base, "name")) layer.name = string_attribute(base, "name", src + prefix);
  if (has_attribute(base, "config")) {
    const Json config =
        parse_json_text(string_attribute(base, "config", src + prefix), src + ": " + prefix + " attribute config");
    if (config.is_object() && config.contains("objective")) layer.objective = config["objective"];
    if (config.is_object()) layer.config = config;
  }
  if (layer.objective.is_null() && has_attribute(base, "objective"))
    layer.objective = Json{{"type", string_attribute(base, "objective", src + prefix)}};
  const hid_t file = base;
  const std::string pg_where = src + ": " + prefix + "/pattern";
  if (H5Lexists(file, "pattern", H5P_DEFAULT) <= 0) fail_input(src, "has no " + prefix + "/pattern group");
  Handle pg(H5Gopen2(file, "pattern", H5P_DEFAULT), H5Gclose);
  if (pg < 0) fail_input(pg_where, "is not a group");
  const std::int64_t width = int_attribute(pg, "width", pg_where), height = int_attribute(pg, "height", pg_where);
  const Json shapes = parse_json_text(string_attribute(pg, "shapes", pg_where), pg_where + " attribute shapes");

  const std::string where = src + ": " + prefix + "/pattern/final";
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
    fail_input(where, std::to_string(rows) + " instances exceed the limit of " + std::to_string(limits.max_instances) +
                          " (LIGHTPLAN_MEMORY_BUDGET, docs/limits.md)");
  // HDF5 converts compounds member by member, by name, and leaves members the file lacks
  // untouched: check every one is there before reading.
  Handle ftype(H5Dget_type(ds), H5Tclose);
  if (H5Tget_class(ftype) != H5T_COMPOUND) fail_input(where, "is not a table of instance rows");
  for (const char* m : {"x", "y", "scale", "rotation", "shape", "color"})
    if (H5Tget_member_index(ftype, m) < 0) fail_input(where, std::string("rows have no '") + m + "' field");
  const bool ids = H5Tget_member_index(ftype, "id") >= 0;  // runs before version 2 of the pattern have none
  std::vector<h5::InstanceRow> data(rows);
  Handle mtype = h5::instance_row_type(ids);
  if (rows > 0 && H5Dread(ds, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, data.data()) < 0)
    fail_input(
        where,
        "rows cannot be read as x, y, scale (float64), rotation (float64[3]), shape (int32), color (float32[3]), "
        "id (uint64)");

  layer.pattern = pattern_from_rows(data, width, height, shapes, where, fs::absolute(path).parent_path(), limits, ids);
  if (has_attribute(pg, "groups")) {
    const std::string at = pg_where + " attribute groups";
    if (!ids) fail_input(at, "needs instance ids (an 'id' field in " + prefix + "/pattern/final's rows)");
    layer.pattern.groups = read_motion_groups(parse_json_text(string_attribute(pg, "groups", pg_where), at), at, "");
  }
  return layer;
}

std::string name_list(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

// A layer group whose final pattern was written: the layer ran to its end (done or stopped).
bool layer_finished(hid_t group) {
  const std::string status = has_attribute(group, "status") ? h5::get_string_attribute(group, "status") : "";
  return status == "done" || status == "stopped";
}

}  // namespace

Pattern pattern_from_rows(const std::vector<h5::InstanceRow>& rows, std::int64_t width, std::int64_t height,
                          const Json& shapes, const std::string& where, const fs::path& base_dir,
                          const PatternLimits& limits, bool with_ids) {
  Json doc = {{"width", width}, {"height", height}, {"shapes", shapes}, {"instances", Json::array()}};
  auto& list = doc["instances"];
  for (const auto& r : rows) {
    list.push_back({{"x", r.x},
                    {"y", r.y},
                    {"scale", r.scale},
                    {"rotation", {r.rotation[0], r.rotation[1], r.rotation[2]}},
                    {"shape", r.shape},
                    {"color", {r.color[0], r.color[1], r.color[2]}}});
    if (with_ids) list.back()["id"] = r.id;
  }
  Pattern p = pattern_from_json(doc, where, base_dir, limits);
  p.has_ids = with_ids;  // an empty table too: the run's patterns have identities
  return p;
}

std::vector<RunLayer> load_run_layers(const fs::path& path, const PatternLimits& limits,
                                      std::vector<std::string>* unfinished) {
  OpenRun run = open_run(path, unfinished != nullptr);
  std::vector<RunLayer> out;
  if (run.names.empty()) {
    out.push_back(read_layer(run.file, run.src, "", path, limits));
    return out;
  }
  for (std::size_t k = 0; k < run.names.size(); ++k) {
    const std::string g = "/layers/" + std::to_string(k);
    Handle lg(H5Gopen2(run.file, g.c_str(), H5P_DEFAULT), H5Gclose);
    // A layer killed while it ran has no final pattern; it and every later one are unfinished.
    if (unfinished && k > 0 && !layer_finished(lg)) {
      unfinished->assign(run.names.begin() + static_cast<std::ptrdiff_t>(k), run.names.end());
      break;
    }
    out.push_back(read_layer(lg, run.src, g, path, limits));
  }
  if (unfinished) unfinished->insert(unfinished->end(), run.missing.begin(), run.missing.end());
  return out;
}

Pattern load_run_pattern(const fs::path& path, const PatternLimits& limits) {
  OpenRun run = open_run(path);
  if (!run.names.empty())
    fail_input(run.src, "is a layered run (layers: " + name_list(run.names) + "); choose one with --layer");
  return read_layer(run.file, run.src, "", path, limits).pattern;
}

RunLayer load_run_layer(const fs::path& path, const std::string& layer, const PatternLimits& limits) {
  OpenRun run = open_run(path);
  if (run.names.empty()) {
    if (layer.empty()) return read_layer(run.file, run.src, "", path, limits);
    fail_input(run.src, "--layer " + layer + ": this run has no layers");
  }
  for (std::size_t k = 0; k < run.names.size(); ++k) {
    if (run.names[k] != layer && std::to_string(k) != layer) continue;
    const std::string g = "/layers/" + std::to_string(k);
    Handle lg(H5Gopen2(run.file, g.c_str(), H5P_DEFAULT), H5Gclose);
    return read_layer(lg, run.src, g, path, limits);
  }
  fail_input(run.src, (layer.empty() ? std::string("is a layered run") : "has no layer '" + layer + "'") +
                          " (layers: " + name_list(run.names) + "); choose one with --layer NAME or its index");
}

}  // namespace lp
