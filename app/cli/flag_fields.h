#pragma once
// The config fields the command line set. The flags are written into the config so that they are
// checked like its own keys, but an error about such a field must name the flag that set it
// and the field ("--shapes: /shapes/1: unknown built-in shape ..."), not the config file, which
// never held it.
#include <string>
#include <utility>
#include <vector>

#include "framework/core/error.h"

namespace lp::cli {

class FlagFields {
 public:
  // An error "<source>: <pointer>..." about `pointer` (a JSON pointer, "/shapes/0") or a field
  // under it becomes "<label>...". Later fields win over earlier ones at the same pointer.
  void add(std::string pointer, std::string label);
  // `e` naming the flag when it is about a field a flag set; otherwise `e` as it was.
  InputError blame(const InputError& e, const std::string& source) const;

 private:
  std::vector<std::pair<std::string, std::string>> fields_;
};

// "strategy.lambda_cre=0.2" -> "/strategy/lambda_cre": the field a --set assignment writes.
std::string set_pointer(const std::string& assignment);

}  // namespace lp::cli
