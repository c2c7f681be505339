#include "app/jobs/job_warnings.h"

#include <stdexcept>

namespace lp {

void require_warn_sink(const WarnFn& warn, const char* request) {
  if (!warn) {
    std::string what = request;
    what += ": no warning sink (the request's `warn` is empty)";
    throw std::logic_error(what);
  }
}

}  // namespace lp
