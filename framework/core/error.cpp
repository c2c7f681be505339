#include "framework/core/error.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstring>

namespace lp {

void fail_input(const std::string& where, const std::string& what) {
  throw InputError(where.empty() ? what : where + ": " + what);
}

void fail_output(const std::string& file, const std::string& reason) {
  throw OutputError(file + ": cannot write: " + reason);
}

std::string errno_reason() { return errno != 0 ? std::strerror(errno) : "the write failed"; }

std::string quote_number(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

}  // namespace lp
