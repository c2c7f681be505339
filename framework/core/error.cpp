#include "framework/core/error.h"

#include <charconv>
#include <cmath>

namespace lp {

void fail_input(const std::string& where, const std::string& what) {
  throw InputError(where.empty() ? what : where + ": " + what);
}

std::string quote_number(double v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, res.ptr);
}

}  // namespace lp
