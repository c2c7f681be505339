#pragma once
// The studio's fuzz target's second input form (fuzz/studio_fuzzer.cpp), shared with the
// regression replay in tests/fuzz_regressions_test.cpp: "WIRE\n" then the bytes of one TCP
// connection to a real studio server on loopback, through its request head gate and httplib's
// parser. Each "\xff\xff" in them is a 20 ms pause (a trickling client; at most 16 count), so a
// head may miss the server's deadline (0.25 s here); several requests in one input are pipelined;
// NUL bytes go as they are, in paths and bodies alike; "$HOST" becomes the server's host:port.
#include <string>

namespace lp::studio {
class Studio;
}

namespace lp::test {

inline constexpr char kWirePrefix[] = "WIRE\n";

// "" if the server answered as it must (nothing, or one HTTP/1.1 answer below 500 whose 4xx body
// is a JSON error, within 5 s, the connection then closed); else what it did. The first call
// starts the server over `studio`, which must outlive every call.
std::string check_studio_wire(studio::Studio& studio, const std::string& bytes);

}  // namespace lp::test
