#pragma once
// A warning a job raises is said, not printed: each front end shows it its way (the CLI on its
// error stream, the studio in the job's state beside its message, the Python module through
// warnings.warn). Jobs take one as a request field with no default, so no caller's warnings can
// go where its user does not look.
#include <functional>
#include <string>

namespace lp {

using WarnFn = std::function<void(const std::string& message)>;

// Throws std::logic_error (an internal failure: a front end forgot its sink) when `warn` is
// empty; each job calls it on entry, so the omission shows on every run, not on the first warning.
void require_warn_sink(const WarnFn& warn, const char* request);

}  // namespace lp
