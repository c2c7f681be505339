#pragma once
// The one include of cpp-httplib. Debian builds it as a library (libcpp-httplib.so) with TLS,
// zlib and brotli: the pkg-config flags (CMake target PkgConfig::HTTPLIB) must match it, and
// its sends are made without MSG_NOSIGNAL, so the studio ignores SIGPIPE (app/cli/cmd_studio.cpp).
// Include it after every other header: it brings in <resolv.h>, whose macro _res breaks Eigen's
// headers (which name parameters _res).
#include <httplib.h>
