// Process-wide setup for every fuzz target (LLVMFuzzerInitialize) and the shared helpers.
#include "fuzz/fuzz_common.h"

#include <sanitizer/common_interface_defs.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <memory>
#include <system_error>

#include <tbb/global_control.h>

namespace lp::fuzz {

namespace {

struct Scratch {
  std::filesystem::path path;
  Scratch() {
    std::error_code ec;
    const auto base = std::filesystem::temp_directory_path(ec);
    path = (ec ? std::filesystem::path("/tmp") : base) / ("lightplan-fuzz-" + std::to_string(::getpid()));
    std::filesystem::create_directories(path);
  }
  ~Scratch() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
};

int g_report_fd = 2;

}  // namespace

const std::filesystem::path& scratch_dir() {
  static const Scratch s;
  return s.path;
}

void unexpected_exception(const char* type, const char* what) {
  // Written to the saved stderr: the image code may have pointed fd 2 at /dev/null meanwhile.
  dprintf(g_report_fd, "\n==lightplan-fuzz== FINDING: exception other than lp::InputError escaped: %s: %s\n", type,
          what);
  std::abort();
}

}  // namespace lp::fuzz

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // framework/image silences fd 2 while OpenImageIO decodes (libpng prints its own copy of each
  // error). A sanitizer report raised inside that window would vanish, so reports go to a copy
  // of the original stderr instead.
  const int fd = ::dup(2);
  if (fd >= 0) {
    lp::fuzz::g_report_fd = fd;
    __sanitizer_set_report_fd(reinterpret_cast<void*>(static_cast<std::uintptr_t>(fd)));
  }
  // One thread per fuzzing process: findings reproduce, and parallel code paths (TBB) still run.
  static const auto single_thread =
      std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, 1);
  (void)lp::fuzz::scratch_dir();
  return 0;
}
