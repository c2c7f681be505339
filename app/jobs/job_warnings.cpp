#include "app/jobs/job_warnings.h"

#include <cstdio>

#include "framework/core/error.h"

namespace lp {

void warn_on_stderr(const std::string& message) {
  std::fprintf(stderr, "%s\n", printable("lightplan: warning: " + message).c_str());
}

}  // namespace lp
