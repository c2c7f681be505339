#pragma once
// What every fuzz target shares (docs/fuzzing.md). A target is one file that defines
// LLVMFuzzerTestOneInput and calls lp::fuzz::run() around the project's own loading code:
//
//   extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
//     return lp::fuzz::run([&] { lp::load_something(lp::fuzz::bytes(data, size), "fuzz.ext"); });
//   }
//
// plus one line in fuzz/CMakeLists.txt: lightplan_fuzz_target(something).
//
// lp::InputError is the expected way to refuse bad bytes. Any other exception is a finding:
// run() prints it and aborts, so libFuzzer saves the input. Crashes, sanitizer reports and leaks
// are findings by themselves.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>

#include "framework/core/error.h"

namespace lp::fuzz {

inline std::string bytes(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Prints an unexpected exception as a finding and aborts (never returns).
[[noreturn]] void unexpected_exception(const char* type, const char* what);

template <class Body>
int run(Body&& body) {
  try {
    body();
  } catch (const lp::InputError&) {
    // Bad input, refused the way the project promises: not a finding.
  } catch (const std::exception& e) {
    unexpected_exception(typeid(e).name(), e.what());
  } catch (...) {
    unexpected_exception("(not a std::exception)", "");
  }
  return 0;
}

// An empty folder created once per process (removed at exit) for targets that need a base
// directory: nothing the input names can be found in it unless the target puts it there.
const std::filesystem::path& scratch_dir();

}  // namespace lp::fuzz
