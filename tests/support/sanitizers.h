#pragma once
// Tests whose point is a size, a time or a memory bound, skipped in the sanitizer tree.
//
// The sanitizer tree (scripts/build.sh asan) looks for memory errors and undefined behaviour; it
// runs every code path through the smaller tests beside these. What these add is scale (tens of
// thousands of instances, a thousand frames, twenty SIGKILLs, a brute-force reference on a large
// frame) that AddressSanitizer makes 3-10x slower and whose bounds (RSS, seconds) its shadow
// memory and checks distort; the Release tree runs them. Skipping them saves about three minutes
// of the sanitizer phase on 2 cores (benchmarks/RESULTS.md, "CI time").

#include <gtest/gtest.h>

namespace lp::test {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kUnderAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kUnderAddressSanitizer = true;
#else
inline constexpr bool kUnderAddressSanitizer = false;
#endif
#else
inline constexpr bool kUnderAddressSanitizer = false;
#endif

}  // namespace lp::test

// First statement of such a test; `why` says what the Release tree checks that this tree need not.
#define LIGHTPLAN_SCALE_TEST_NOT_UNDER_SANITIZERS(why) \
  if (::lp::test::kUnderAddressSanitizer) GTEST_SKIP() << "scale test, run by the Release tree: " << why
