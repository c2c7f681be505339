#pragma once
// A warning a job raises is said, not printed: each front end shows it its way (the CLI on
// stderr, the studio in the job's state beside its message, the Python module through
// warnings.warn). Jobs take one as a request field; the default is the CLI's.
#include <functional>
#include <string>

namespace lp {

using WarnFn = std::function<void(const std::string& message)>;

// The CLI's way: "lightplan: warning: MESSAGE" on stderr, control characters escaped.
void warn_on_stderr(const std::string& message);

}  // namespace lp
