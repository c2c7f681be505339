#pragma once
// How fuzz/assimp_fuzzer.cpp (and tests/fuzz_regressions_test.cpp, replaying its seeds and
// findings) reads one input: the first byte picks the format, the rest is the file. One target
// for the six formats shares the fuzzing time the CI run already had, and the mutator can move
// an input from one importer to another by one byte.
#include <string>
#include <utility>

namespace lp::fuzz {

inline constexpr const char* kAssimpNames[] = {"fuzz.fbx", "fuzz.obj", "fuzz.dae", "fuzz.ply", "fuzz.stl", "fuzz.3ds"};

// {name with the format's extension, file bytes}; an empty input is an empty .fbx.
inline std::pair<std::string, std::string> assimp_input(const std::string& bytes) {
  if (bytes.empty()) return {kAssimpNames[0], ""};
  const auto pick = static_cast<unsigned char>(bytes[0]) % 6;
  return {kAssimpNames[pick], bytes.substr(1)};
}

}  // namespace lp::fuzz
