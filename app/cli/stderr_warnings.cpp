#include "app/cli/stderr_warnings.h"

#include <cstdio>

#include "framework/core/error.h"

namespace lp {

void warn_on_stderr(const std::string& message) {
  std::string line = "lightplan: warning: ";
  line += message;
  std::fprintf(stderr, "%s\n", printable(line).c_str());
}

}  // namespace lp
