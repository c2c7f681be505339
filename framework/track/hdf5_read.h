#pragma once
// Reading run files that may still be written: an SWMR reader (falling back to a plain one for
// files without the latest format) and whole 1-D datasets, refreshed first so a live file shows
// its newest flushed rows. Failures throw std::runtime_error naming what was read.
//
// Every reader of run files, sweep indexes and animation files opens them with open_reader: a
// damaged file is refused at once (HDF5's SWMR retries would otherwise sleep for minutes), and
// so is a file that reaches outside itself (an external link, a virtual dataset, external raw
// storage), before anything is read from it: every link is walked when the file opens.
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "framework/track/hdf5_util.h"

namespace lp::h5 {

// Which external links a file may hold: none (run and animation files), or links to files in
// its own folder or below it, named relatively without "..": a sweep index links its runs so.
enum class ExternalLinks { Refuse, BelowItsFolder };

// Throws InputError "<where>: <why>" (where: the name the user knows the file by; default: path).
Handle open_reader(const std::filesystem::path& path, const std::string& where = "",
                   ExternalLinks links = ExternalLinks::Refuse);

// An attribute's number, or `fallback` when the object has no such attribute.
template <class T>
T number_attribute(hid_t object, const char* name, hid_t mem_type, T fallback) {
  if (H5Aexists(object, name) <= 0) return fallback;
  Handle a(check(H5Aopen(object, name, H5P_DEFAULT), name), H5Aclose);
  T v{};
  check_status(H5Aread(a, mem_type, &v), name);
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
  if (!v.empty()) check_status(H5Dread(d, mem_type, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data()), name);
  return v;
}

// The /iterations column `name` (z_min, z_reference, wall_s, evaluations, ...) of the run group
// `group` ("" for a flat run, "/layers/<k>") as doubles, whatever the schema: a z column of
// version 4 is read from its integer sums (z_min_sum) as sum / z_divisor, bit for bit the
// optimizer's z (kNoZSum: NaN), and every column is cut to the rows /iterations/committed names,
// so a live or killed file's columns come out the same length. "iteration" names each row's
// iteration (rows past the size cap may be left out: docs/run-file-format.md); files before
// version 4 have a row for every iteration. Throws std::runtime_error naming the dataset when
// the column is missing.
std::vector<double> read_iteration_column(hid_t file, const std::string& group, const std::string& name);
// The rows every /iterations column holds: /iterations/committed (version 4) or, in older files,
// -1 (their columns are cut to the shortest by the caller).
std::int64_t committed_iterations(hid_t file, const std::string& group);

}  // namespace lp::h5
