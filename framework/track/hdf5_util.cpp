#include "framework/track/hdf5_util.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

namespace lp::h5 {

namespace {
// The innermost entry of HDF5's error stack ("unable to lock file, errno = 11, ..."): the reason,
// where the outer entries only name the API call.
std::string innermost_error() {
  std::string desc;
  H5Ewalk2(
      H5E_DEFAULT, H5E_WALK_DOWNWARD,
      [](unsigned, const H5E_error2_t* e, void* out) -> herr_t {
        if (e && e->desc && *e->desc) *static_cast<std::string*>(out) = e->desc;
        return 0;
      },
      &desc);
  // The OS's words when HDF5 quotes them ("..., error message = 'File too large', ..."), else
  // the description on one line, shortened.
  const std::string quoted = "error message = '";
  if (const auto at = desc.find(quoted); at != std::string::npos) {
    const auto from = at + quoted.size(), to = desc.find('\'', from);
    if (to != std::string::npos) desc = desc.substr(from, to - from);
  }
  for (char& c : desc)
    if (c == '\n' || c == '\r' || c == '\t') c = ' ';
  if (desc.size() > 160) desc = desc.substr(0, 157) + "...";
  return desc.empty() ? "" : " (" + desc + ")";
}
}  // namespace

std::uint64_t reserve_room(hid_t file, const std::string& path, std::uint64_t reserve) {
  haddr_t eoa = 0;
  check_status(H5Fget_eoa(file, &eoa), "read the run file's size");
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd < 0)
    throw std::runtime_error(std::string("HDF5: cannot reserve space for the run file (") + std::strerror(errno) + ")");
  const int rc = ::posix_fallocate(fd, 0, static_cast<off_t>(eoa + reserve));
  ::close(fd);
  if (rc != 0)
    throw std::runtime_error(std::string("HDF5: cannot reserve space for the run file (") + std::strerror(rc) + ")");
  return eoa;
}

void silence_errors() { H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr); }

hid_t check(hid_t id, const char* what) {
  if (id < 0) throw std::runtime_error(std::string("HDF5: cannot ") + what + innermost_error());
  return id;
}

void check_status(herr_t status, const char* what) {
  if (status < 0) throw std::runtime_error(std::string("HDF5: cannot ") + what + innermost_error());
}

Handle latest_format_access() {
  Handle fapl(check(H5Pcreate(H5P_FILE_ACCESS), "create file access properties"), H5Pclose);
  check_status(H5Pset_libver_bounds(fapl, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST), "request the SWMR file format");
  return fapl;
}

Handle vl_string_type() {
  Handle t(check(H5Tcopy(H5T_C_S1), "copy the string type"), H5Tclose);
  check_status(H5Tset_size(t, H5T_VARIABLE), "make a string type");
  check_status(H5Tset_cset(t, H5T_CSET_UTF8), "make a UTF-8 string type");
  return t;
}

Handle instance_row_type(bool with_id) {
  Handle t(check(H5Tcreate(H5T_COMPOUND, sizeof(InstanceRow)), "create the instance type"), H5Tclose);
  const hsize_t three = 3;
  Handle d3(check(H5Tarray_create2(H5T_NATIVE_DOUBLE, 1, &three), "create a double[3] type"), H5Tclose);
  Handle f3(check(H5Tarray_create2(H5T_NATIVE_FLOAT, 1, &three), "create a float[3] type"), H5Tclose);
  check_status(H5Tinsert(t, "x", offsetof(InstanceRow, x), H5T_NATIVE_DOUBLE), "build the instance type");
  check_status(H5Tinsert(t, "y", offsetof(InstanceRow, y), H5T_NATIVE_DOUBLE), "build the instance type");
  check_status(H5Tinsert(t, "scale", offsetof(InstanceRow, scale), H5T_NATIVE_DOUBLE), "build the instance type");
  check_status(H5Tinsert(t, "rotation", offsetof(InstanceRow, rotation), d3), "build the instance type");
  check_status(H5Tinsert(t, "shape", offsetof(InstanceRow, shape), H5T_NATIVE_INT32), "build the instance type");
  check_status(H5Tinsert(t, "color", offsetof(InstanceRow, color), f3), "build the instance type");
  if (with_id)
    check_status(H5Tinsert(t, "id", offsetof(InstanceRow, id), H5T_NATIVE_UINT64), "build the instance type");
  return t;
}

namespace {
Handle open_or_create_attribute(hid_t object, const char* name, hid_t type) {
  if (H5Aexists(object, name) > 0) check_status(H5Adelete(object, name), "replace an attribute");
  Handle space(check(H5Screate(H5S_SCALAR), "create a scalar space"), H5Sclose);
  return Handle(check(H5Acreate2(object, name, type, space, H5P_DEFAULT, H5P_DEFAULT), name), H5Aclose);
}
}  // namespace

void set_string_attribute(hid_t object, const char* name, const std::string& value) {
  Handle t = vl_string_type();
  Handle a = open_or_create_attribute(object, name, t);
  const char* p = value.c_str();
  check_status(H5Awrite(a, t, &p), name);
}

void set_int_attribute(hid_t object, const char* name, std::int64_t value) {
  Handle a = open_or_create_attribute(object, name, H5T_STD_I64LE);
  check_status(H5Awrite(a, H5T_NATIVE_INT64, &value), name);
}

void set_uint_attribute(hid_t object, const char* name, std::uint64_t value) {
  Handle a = open_or_create_attribute(object, name, H5T_STD_U64LE);
  check_status(H5Awrite(a, H5T_NATIVE_UINT64, &value), name);
}

void set_double_attribute(hid_t object, const char* name, double value) {
  Handle a = open_or_create_attribute(object, name, H5T_IEEE_F64LE);
  check_status(H5Awrite(a, H5T_NATIVE_DOUBLE, &value), name);
}

std::string get_string_attribute(hid_t object, const char* name) {
  Handle a(check(H5Aopen(object, name, H5P_DEFAULT), name), H5Aclose);
  Handle t = vl_string_type();
  char* p = nullptr;
  check_status(H5Aread(a, t, &p), name);
  std::string s = p ? p : "";
  H5free_memory(p);
  return s;
}

void create_table(hid_t parent, const char* name, hid_t type, std::int64_t columns, std::int64_t chunk_rows,
                  bool compress) {
  const int rank = columns > 0 ? 2 : 1;
  hsize_t dims[2] = {0, static_cast<hsize_t>(columns)};
  hsize_t maxdims[2] = {H5S_UNLIMITED, static_cast<hsize_t>(columns)};
  hsize_t chunk[2] = {static_cast<hsize_t>(chunk_rows), static_cast<hsize_t>(columns)};
  Handle space(check(H5Screate_simple(rank, dims, maxdims), name), H5Sclose);
  Handle props(check(H5Pcreate(H5P_DATASET_CREATE), name), H5Pclose);
  check_status(H5Pset_chunk(props, rank, chunk), name);
  if (compress) {
    // Level 1: at 100,000 rows a second the writer thread must keep up; higher levels saved
    // little on these columns (benchmarks/RESULTS.md, run-file size).
    check_status(H5Pset_shuffle(props), name);
    check_status(H5Pset_deflate(props, 1), name);
  }
  Handle ds(check(H5Dcreate2(parent, name, type, space, H5P_DEFAULT, props, H5P_DEFAULT), name), H5Dclose);
}

Handle no_reuse_creation() {
  Handle fcpl(check(H5Pcreate(H5P_FILE_CREATE), "create file creation properties"), H5Pclose);
  check_status(H5Pset_file_space_strategy(fcpl, H5F_FSPACE_STRATEGY_NONE, 0, 1), "keep freed file space unused");
  return fcpl;
}

void create_counter(hid_t parent, const char* name, std::int64_t n) {
  const hsize_t dims[1] = {static_cast<hsize_t>(n)};
  Handle space(check(H5Screate_simple(1, dims, nullptr), name), H5Sclose);
  Handle props(check(H5Pcreate(H5P_DATASET_CREATE), name), H5Pclose);
  check_status(H5Pset_layout(props, H5D_CONTIGUOUS), name);
  check_status(H5Pset_alloc_time(props, H5D_ALLOC_TIME_EARLY), name);
  Handle ds(check(H5Dcreate2(parent, name, H5T_STD_I64LE, space, H5P_DEFAULT, props, H5P_DEFAULT), name), H5Dclose);
  const std::vector<std::int64_t> zeros(static_cast<std::size_t>(n), 0);
  write_counter(ds, zeros.data());
}

void write_counter(hid_t dataset, const std::int64_t* values) {
  check_status(H5Dwrite(dataset, H5T_NATIVE_INT64, H5S_ALL, H5S_ALL, H5P_DEFAULT, values), "write the committed rows");
}

void append_rows(hid_t dataset, hid_t type, const void* data, std::int64_t rows, std::int64_t columns) {
  if (rows <= 0) return;
  const int rank = columns > 0 ? 2 : 1;
  Handle old_space(check(H5Dget_space(dataset), "read a table's size"), H5Sclose);
  hsize_t dims[2] = {0, 0};
  H5Sget_simple_extent_dims(old_space, dims, nullptr);
  const hsize_t start_row = dims[0];
  hsize_t new_dims[2] = {start_row + static_cast<hsize_t>(rows), static_cast<hsize_t>(columns)};
  check_status(H5Dset_extent(dataset, new_dims), "extend a table");
  Handle file_space(check(H5Dget_space(dataset), "read a table's size"), H5Sclose);
  hsize_t start[2] = {start_row, 0};
  hsize_t count[2] = {static_cast<hsize_t>(rows), static_cast<hsize_t>(columns)};
  check_status(H5Sselect_hyperslab(file_space, H5S_SELECT_SET, start, nullptr, count, nullptr), "select rows");
  Handle mem_space(check(H5Screate_simple(rank, count, nullptr), "make a row space"), H5Sclose);
  check_status(H5Dwrite(dataset, type, mem_space, file_space, H5P_DEFAULT, data), "append rows");
}

}  // namespace lp::h5
