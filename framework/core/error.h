#pragma once
// Errors that reach the user. InputError is bad input (exit code 2); anything else that escapes
// to main is an internal failure (exit code 1). The message is the whole line after
// "lightplan: error: ", so it must name the file, the field or the value, and what was expected.
#include <stdexcept>
#include <string>

namespace lp {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "<where>: <what>", the shape of every input error.
[[noreturn]] void fail_input(const std::string& where, const std::string& what);

// Formats a number the way error messages quote values: shortest round-trip form.
std::string quote_number(double v);

}  // namespace lp
