#pragma once
// The differential program of fuzz/incremental_fuzzer.cpp, shared with the regression replay in
// tests/fuzz_regressions_test.cpp: bytes -> a guide, a pattern and change sets, each scored
// incrementally and by full evaluation. See the fuzzer's opening comment.
#include <cstddef>
#include <cstdint>
#include <string>

namespace lp::test {

// "" when every incremental score equalled its full evaluation; else what differed.
std::string run_incremental_program(const std::uint8_t* data, std::size_t size);

}  // namespace lp::test
