// What opening a run file costs (issue 29, item 5): open_reader walks every global heap collection
// of the file before HDF5 reads it (framework/track/hdf5_heaps.h), which is a pass over the whole
// file: is that pass what a large file's open costs? The file is made here: a 50 MB HDF5 file,
// mostly a chunked dataset of incompressible bytes (as a run's deflated /iterations and
// /references are), with string attributes in a global heap, as a run file has. The page cache is
// warm after the first iteration (a cold read is the disk's cost, whatever walks it).
#include <benchmark/benchmark.h>
#include <hdf5.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "framework/track/hdf5_heaps.h"
#include "framework/track/hdf5_read.h"

namespace {

namespace fs = std::filesystem;

const fs::path& bench_run_file_50mb() {
  static const fs::path path = [] {
    const fs::path p = fs::temp_directory_path() / ("lightplan-bench-run-" + std::to_string(::getpid()) + ".h5");
    const hid_t f = H5Fcreate(p.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    const hsize_t n = hsize_t{50} << 20, chunk = hsize_t{1} << 20;
    const hid_t space = H5Screate_simple(1, &n, nullptr);
    const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(dcpl, 1, &chunk);
    const hid_t d = H5Dcreate2(f, "references_images", H5T_NATIVE_UINT8, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    std::vector<std::uint8_t> bytes(n);
    std::uint64_t x = 88172645463325252ull;  // xorshift: no accidental "GCOL" pattern bias
    for (auto& b : bytes) {
      x ^= x << 13, x ^= x >> 7, x ^= x << 17;
      b = static_cast<std::uint8_t>(x >> 32);
    }
    H5Dwrite(d, H5T_NATIVE_UINT8, H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes.data());
    const hid_t str = H5Tcopy(H5T_C_S1);
    H5Tset_size(str, H5T_VARIABLE);
    const hid_t scalar = H5Screate(H5S_SCALAR);
    for (int i = 0; i < 20; ++i) {
      const std::string name = "config_" + std::to_string(i), value(2000, 'a' + i % 26);
      const char* v = value.c_str();
      const hid_t a = H5Acreate2(f, name.c_str(), str, scalar, H5P_DEFAULT, H5P_DEFAULT);
      H5Awrite(a, str, &v);
      H5Aclose(a);
    }
    H5Sclose(scalar), H5Tclose(str), H5Dclose(d), H5Pclose(dcpl), H5Sclose(space), H5Fclose(f);
    return p;
  }();
  return path;
}

void BM_GlobalHeapWalk50MB(benchmark::State& state) {
  const fs::path& p = bench_run_file_50mb();
  for (auto _ : state) benchmark::DoNotOptimize(lp::h5::global_heap_problem(p));
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations()) * static_cast<std::int64_t>(fs::file_size(p)));
}
BENCHMARK(BM_GlobalHeapWalk50MB)->Unit(benchmark::kMillisecond);

void BM_OpenReader50MB(benchmark::State& state) {  // the walk, HDF5's open and the link check
  const fs::path& p = bench_run_file_50mb();
  for (auto _ : state) benchmark::DoNotOptimize(lp::h5::open_reader(p));
}
BENCHMARK(BM_OpenReader50MB)->Unit(benchmark::kMillisecond);

void BM_HeapWalkAfterTheFileIsRemoved(benchmark::State& state) {  // not a benchmark: the clean-up
  for (auto _ : state) {
  }
  std::error_code ec;
  fs::remove(bench_run_file_50mb(), ec);
}
BENCHMARK(BM_HeapWalkAfterTheFileIsRemoved)->Iterations(1);

}  // namespace
