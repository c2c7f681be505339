#pragma once
// Errors that reach the user. InputError is bad input (exit code 2); OutputError is an output
// that could not be written (exit code 1: a full disk or a read-only folder is not bad input);
// anything else that escapes to main is an internal failure (exit code 1). The message of either
// error is the whole line after "lightplan: error: ", so it must name the file, the field or the
// value, and what was expected or what went wrong.
#include <stdexcept>
#include <string>

namespace lp {

class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "<where>: <what>", the shape of every input error.
[[noreturn]] void fail_input(const std::string& where, const std::string& what);

class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "<file>: cannot write: <reason>", the shape of every output error. `file` is the output the
// user named (never its temporary); `reason` is the OS's (strerror) or the writing program's.
[[noreturn]] void fail_output(const std::string& file, const std::string& reason);
// strerror(errno) for `reason`, or "the write failed" where a stream left errno at 0.
std::string errno_reason();

// `text` with control characters (C0, DEL, and C1 as UTF-8) written as \xNN: a message quotes file
// names, run-file attributes and command names as they come, and raw ESC or BEL bytes would
// reach the terminal (set its title, clear the screen) or split the one line. Every message is
// printed through this.
std::string printable(const std::string& text);

// Formats a number the way error messages quote values: shortest round-trip form.
std::string quote_number(double v);

}  // namespace lp
