#pragma once
// The CLI's warning sink, which every command passes to the jobs it runs.
#include <string>

namespace lp {

// "lightplan: warning: MESSAGE" on stderr, control characters escaped.
void warn_on_stderr(const std::string& message);

}  // namespace lp
