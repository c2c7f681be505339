#pragma once
// A request written as one string, "METHOD TARGET\nBODY", split the way the server splits a
// real one (the target URL-decoded and its query parsed by cpp-httplib's own functions): the
// fuzz target's input format, replayed by tests/fuzz_regressions_test.cpp.
#include <string>

#include "app/studio/studio.h"

namespace lp::studio {

ApiRequest parse_raw_request(const std::string& text);

}  // namespace lp::studio
