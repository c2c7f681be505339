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

// Turns off HDF5's own printing of its error stack for the calling thread. The library is built
// thread-safe, so each thread has its own stack with printing on: a full disk once printed
// thousands of lines from the run file's writer thread. main() calls this, and so does every
// thread that calls HDF5; errors reach the user as our one line (check(), check_status()).
void silence_errors();

// Reserves disk space (posix_fallocate) for `reserve` bytes past what HDF5 has allocated in the
// open `file` at `path` (its end of address space), and returns that end. A write that fails in
// the middle of a flush leaves a superblock claiming bytes that never reached the disk, and the
// file no longer opens ("truncated file"); reserved first, a full disk or a file-size limit fails
// here, between two flushes, and the file keeps everything up to the last one. Throws
// std::runtime_error "HDF5: cannot reserve space for the run file (<the system's reason>)".
std::uint64_t reserve_room(hid_t file, const std::string& path, std::uint64_t reserve);

hid_t check(hid_t id, const char* what);
void check_status(herr_t status, const char* what);

// File access properties asking for the latest file format, which SWMR needs (1.10 at least).
Handle latest_format_access();

Handle vl_string_type();
// The in-memory (and in-file) compound type of one pattern instance: x, y, scale,
// rotation[3], shape, color[3] (the pattern file's fields), and with `with_id` the instance's
// identity, id (uint64), which runs of patterns with ids store (docs/run-file-format.md).
struct InstanceRow {
  double x, y, scale;
  double rotation[3];
  std::int32_t shape;
  float color[3];
  std::uint64_t id;
};
Handle instance_row_type(bool with_id = true);

void set_string_attribute(hid_t object, const char* name, const std::string& value);  // creates or overwrites
void set_int_attribute(hid_t object, const char* name, std::int64_t value);
void set_uint_attribute(hid_t object, const char* name, std::uint64_t value);
void set_double_attribute(hid_t object, const char* name, double value);
std::string get_string_attribute(hid_t object, const char* name);

// Creates an extendible dataset of `type` with 0 rows and `columns` columns (0: 1-D), chunked by
// `chunk_rows`, and with `compress` shuffled and deflated. HDF5 may write a compressed table's
// new extent to disk before the batch's flush, so after a SIGKILL such tables can differ in
// length: the run file's /iterations/committed says how many rows every one of them holds.
void create_table(hid_t parent, const char* name, hid_t type, std::int64_t columns, std::int64_t chunk_rows,
                  bool compress = false);
// File creation properties that never reuse freed file space: a rewritten compressed chunk goes
// to a new place while the old one, which the index on disk may still name until the next
// flush, is left as it was, so a SIGKILL in between leaves every committed row readable.
Handle no_reuse_creation();
// A 1-D int64 dataset of `n` zeros, contiguous and allocated at once, so that overwriting it
// under SWMR changes its bytes in place and nothing else; and that overwrite.
void create_counter(hid_t parent, const char* name, std::int64_t n);
void write_counter(hid_t dataset, const std::int64_t* values);
// Appends `rows` rows from `data` (row-major, memory type `type`) to an open table.
void append_rows(hid_t dataset, hid_t type, const void* data, std::int64_t rows, std::int64_t columns);

}  // namespace lp::h5
