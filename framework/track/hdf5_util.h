#pragma once
// Thin helpers over the HDF5 C API for the run file: owned handles, string and number
// attributes, and extendible tables that grow by rows. Every failure throws std::runtime_error
// naming what was being done (HDF5's own error stack printing is turned off).
#include <hdf5.h>

#include <cstdint>
#include <limits>
#include <string>
#include <utility>

namespace lp::h5 {

// An owned hid_t closed with the matching H5*close.
class Handle {
 public:
  using Closer = herr_t (*)(hid_t);
  Handle() = default;
  Handle(hid_t id, Closer close) : id_(id), close_(close) {}
  Handle(Handle&& o) noexcept : id_(std::exchange(o.id_, -1)), close_(o.close_) {}
  Handle& operator=(Handle&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, -1);
      close_ = o.close_;
    }
    return *this;
  }
  ~Handle() { reset(); }
  void reset() {
    if (id_ >= 0 && close_) close_(id_);
    id_ = -1;
  }
  hid_t get() const { return id_; }
  hid_t release() { return std::exchange(id_, -1); }
  operator hid_t() const { return id_; }

 private:
  hid_t id_ = -1;
  Closer close_ = nullptr;
};

inline constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

hid_t check(hid_t id, const char* what);
void check_status(herr_t status, const char* what);

// File access properties asking for the latest file format, which SWMR needs (1.10 at least).
Handle latest_format_access();

Handle vl_string_type();
// The in-memory (and in-file) compound type of one pattern instance: x, y, scale,
// rotation[3], shape, color[3] (the pattern file's fields).
struct InstanceRow {
  double x, y, scale;
  double rotation[3];
  std::int32_t shape;
  float color[3];
};
Handle instance_row_type();

void set_string_attribute(hid_t object, const char* name, const std::string& value);  // creates or overwrites
void set_int_attribute(hid_t object, const char* name, std::int64_t value);
void set_uint_attribute(hid_t object, const char* name, std::uint64_t value);
void set_double_attribute(hid_t object, const char* name, double value);
std::string get_string_attribute(hid_t object, const char* name);

// Creates an extendible dataset of `type` with 0 rows and `columns` columns (0: 1-D), chunked by
// `chunk_rows`. Not compressed: with deflated chunks HDF5 wrote some tables' new extents to disk
// before the batch's flush, so a SIGKILL could leave the columns at different lengths.
void create_table(hid_t parent, const char* name, hid_t type, std::int64_t columns, std::int64_t chunk_rows);
// Appends `rows` rows from `data` (row-major, memory type `type`) to an open table.
void append_rows(hid_t dataset, hid_t type, const void* data, std::int64_t rows, std::int64_t columns);

}  // namespace lp::h5
