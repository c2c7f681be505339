#include "framework/track/hdf5_read.h"

#include <string>

#include "framework/core/error.h"

namespace lp::h5 {

namespace {

// An SWMR reader retries a metadata read whose checksum fails (the writer may be mid-flush),
// 100 times by default with a sleep that doubles each time: one damaged byte in a file nobody
// writes held the open for minutes. A few quick tries still cover a torn read of a live file.
constexpr unsigned kReadAttempts = 4;

hid_t open_file(const std::filesystem::path& path) {
  Handle fapl(check(H5Pcreate(H5P_FILE_ACCESS), "create file access properties"), H5Pclose);
  check_status(H5Pset_metadata_read_attempts(fapl, kReadAttempts), "limit the metadata read attempts");
  Handle swmr(check(H5Pcopy(fapl), "copy file access properties"), H5Pclose);
  check_status(H5Pset_libver_bounds(swmr, H5F_LIBVER_LATEST, H5F_LIBVER_LATEST), "set format bounds");
  hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, swmr);
  // A file written without the latest format (another program's, or an old one) refuses SWMR.
  if (f < 0) f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, fapl);
  return f;
}

}  // namespace

Handle open_reader(const std::filesystem::path& path, const std::string& where) {
  silence_errors();
  const std::string name = where.empty() ? path.string() : where;
  Handle file(open_file(path), H5Fclose);
  if (file < 0) fail_input(name, "cannot be opened as HDF5 (not an HDF5 file, or damaged)");
  return file;
}

}  // namespace lp::h5
