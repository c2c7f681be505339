#include "framework/track/run_snapshots.h"

#include <hdf5.h>

#include "framework/core/error.h"
#include "framework/track/hdf5_read.h"

namespace lp {

namespace fs = std::filesystem;
using h5::Handle;

namespace {

std::vector<std::int64_t> read_column(hid_t group, const char* name, const std::string& where) {
  Handle d(H5Dopen2(group, name, H5P_DEFAULT), H5Dclose);
  if (d < 0) fail_input(where, std::string("/references/") + name + " is missing");
  Handle space(H5Dget_space(d), H5Sclose);
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  std::vector<std::int64_t> v(n > 0 ? static_cast<std::size_t>(n) : 0);
  if (n < 0 || H5Sget_simple_extent_ndims(space) != 1 ||
      (!v.empty() && H5Dread(d, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()) < 0))
    fail_input(where, std::string("/references/") + name + " is not a column of integers");
  return v;
}

}  // namespace

RunSnapshots::RunSnapshots(const fs::path& run, const std::string& layer) : path_(run) {
  // Finals first: they check the file (schema, layers) with the run reader's own messages. A
  // run stopped before some layers replays the ones it finished.
  std::vector<std::string> unfinished;
  const std::vector<RunLayer> every = load_run_layers(run, {}, &unfinished);
  std::string chosen_name;
  if (!layer.empty()) chosen_name = load_run_layer(run, layer).name;  // fails naming the layers if there is no such one
  file_ = h5::open_reader(run).release();
  for (std::size_t k = 0; k < every.size(); ++k) {
    const bool chosen = layer.empty() || every[k].name == chosen_name;
    if (!chosen) {
      if (layers_.empty()) below_.push_back(every[k]);
      continue;
    }
    Layer l;
    l.final = every[k];
    l.group = every[k].name.empty() ? "" : "/layers/" + std::to_string(k);
    const std::string where = run.string() + (l.group.empty() ? "" : ": " + l.group);
    const std::string refs = l.group + "/references";
    if (H5Lexists(static_cast<hid_t>(file_), refs.c_str(), H5P_DEFAULT) > 0) {
      Handle g(H5Gopen2(static_cast<hid_t>(file_), refs.c_str(), H5P_DEFAULT), H5Gclose);
      if (H5Lexists(g, "iteration", H5P_DEFAULT) > 0) {
        l.iteration = read_column(g, "iteration", where);
        l.first = read_column(g, "first", where);
        l.count = read_column(g, "count", where);
        if (l.first.size() != l.iteration.size() || l.count.size() != l.iteration.size())
          fail_input(where, "/references: iteration, first and count differ in length");
      }
    }
    layers_.push_back(std::move(l));
  }
  if (snapshots() == 0)
    fail_input(run.string(),
               "/references: no snapshots to replay (the run recorded none: track.pattern_every was 0, it "
               "stopped before its first accepted iteration, or it ended before the size cap, track.mb_per_min, "
               "had room for one of its pattern)");
}

RunSnapshots::~RunSnapshots() {
  if (file_ >= 0) H5Fclose(static_cast<hid_t>(file_));
}

std::size_t RunSnapshots::snapshots() const {
  std::size_t n = 0;
  for (const auto& l : layers_) n += l.iteration.size();
  return n;
}

Pattern RunSnapshots::read(std::size_t k, std::size_t j) const {
  const Layer& l = layers_.at(k);
  const std::string where = path_.string() + ": " + l.group + "/references/instances";
  const std::string name = l.group + "/references/instances";
  Handle d(H5Dopen2(static_cast<hid_t>(file_), name.c_str(), H5P_DEFAULT), H5Dclose);
  if (d < 0) fail_input(where, "is missing");
  Handle space(H5Dget_space(d), H5Sclose);
  hsize_t rows = 0;
  if (H5Sget_simple_extent_ndims(space) != 1 || H5Sget_simple_extent_dims(space, &rows, nullptr) != 1)
    fail_input(where, "is not a 1-D table");
  const std::int64_t first = l.first.at(j), count = l.count.at(j);
  if (first < 0 || count < 0 || static_cast<hsize_t>(first) + static_cast<hsize_t>(count) > rows)
    fail_input(where, "snapshot " + std::to_string(j) + " (rows " + std::to_string(first) + " + " +
                          std::to_string(count) + ") lies outside its " + std::to_string(rows) + " rows");
  const PatternLimits limits;
  if (static_cast<std::size_t>(count) > limits.max_instances)
    fail_input(where, std::to_string(count) + " instances exceed the limit of " + std::to_string(limits.max_instances));
  Handle ftype(H5Dget_type(d), H5Tclose);
  if (H5Tget_class(ftype) != H5T_COMPOUND) fail_input(where, "is not a table of instance rows");
  for (const char* m : {"x", "y", "scale", "rotation", "shape", "color"})
    if (H5Tget_member_index(ftype, m) < 0) fail_input(where, std::string("rows have no '") + m + "' field");
  const bool ids = H5Tget_member_index(ftype, "id") >= 0;
  std::vector<h5::InstanceRow> data(static_cast<std::size_t>(count));
  if (count > 0) {
    const hsize_t start = static_cast<hsize_t>(first), n = static_cast<hsize_t>(count);
    H5Sselect_hyperslab(space, H5S_SELECT_SET, &start, nullptr, &n, nullptr);
    Handle mem(H5Screate_simple(1, &n, nullptr), H5Sclose);
    Handle mtype = h5::instance_row_type(ids);
    if (H5Dread(d, mtype, mem, space, H5P_DEFAULT, data.data()) < 0) fail_input(where, "rows cannot be read");
  }
  const Pattern& f = l.final.pattern;
  Pattern p =
      pattern_from_rows(data, f.width, f.height, Json(f.shapes), where + " (snapshot " + std::to_string(j) + ")",
                        fs::absolute(path_).parent_path(), limits, ids);
  if (p.has_ids) p.groups = f.groups;  // one group structure for the whole run, found before it
  return p;
}

}  // namespace lp
