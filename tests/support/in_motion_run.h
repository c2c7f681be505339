#pragma once
// An in_motion run file read back beside animate's frames: the run's final z, whatever its
// storage (schema 4 keeps it as the frames' integer sum over z_divisor), and the mean in_motion
// takes of the frames animate played at its sampled times (their integer sums, divided once).
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <vector>

#include "framework/track/hdf5_read.h"
#include "framework/track/hdf5_util.h"

namespace lp::test {

inline double in_motion_run_final_z(const std::filesystem::path& run) {
  h5::Handle f = h5::open_reader(run);
  return h5::read_iteration_column(f, "", "z_reference").back();
}

// `sampled`: animate's z of the frames at in_motion's times. The run's divisor is T x the base's.
inline double in_motion_frames_mean(const std::filesystem::path& run, const std::vector<double>& sampled) {
  h5::Handle f = h5::open_reader(run);
  const double divisor = h5::number_attribute<double>(f, "z_divisor", H5T_NATIVE_DOUBLE, 0.0);
  const double base = divisor / static_cast<double>(sampled.size());
  std::int64_t sum = 0;
  for (const double z : sampled) sum += std::llround(z * base);
  return static_cast<double>(sum) / divisor;
}

}  // namespace lp::test
