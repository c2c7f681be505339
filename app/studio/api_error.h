#pragma once
// An API request refused: the HTTP status (always 4xx) and one line for the page, like the
// CLI's error lines ("config: /stop/max_seconds = -1: must be >= 0").
#include <stdexcept>
#include <string>

namespace lp::studio {

class ApiError : public std::runtime_error {
 public:
  ApiError(int status, const std::string& message) : std::runtime_error(message), status_(status) {}
  int status() const { return status_; }

 private:
  int status_;
};

[[noreturn]] inline void refuse(int status, const std::string& message) { throw ApiError(status, message); }

}  // namespace lp::studio
