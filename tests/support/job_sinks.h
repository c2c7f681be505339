#pragma once
// Sinks for tests that run a job (app/jobs) and do not look at what it says: every job requires one.
#include <string>

namespace lp::test {

inline void ignore_warnings(const std::string&) {}

}  // namespace lp::test
