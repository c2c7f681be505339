#include "app/cli/flag_fields.h"

namespace lp::cli {

void FlagFields::add(std::string pointer, std::string label) {
  fields_.emplace_back(std::move(pointer), std::move(label));
}

InputError FlagFields::blame(const InputError& e, const std::string& source) const {
  const std::string message = e.what();
  const std::string head = source + ": ";
  if (message.rfind(head, 0) != 0) return e;
  const std::string rest = message.substr(head.size());
  const std::pair<std::string, std::string>* best = nullptr;
  for (const auto& field : fields_) {
    const std::string& p = field.first;
    // "/shapes/1" must not claim "/shapes/10": the pointer ends where the field's name ends.
    const bool under = rest.rfind(p, 0) == 0 && (rest.size() == p.size() || rest[p.size()] == '/' ||
                                                 rest[p.size()] == ':' || rest[p.size()] == ' ');
    if (under && (!best || p.size() >= best->first.size())) best = &field;
  }
  if (!best) return e;
  return InputError(best->second + rest.substr(best->first.size()));
}

std::string set_pointer(const std::string& assignment) {
  std::string pointer = "/";
  for (const char c : assignment.substr(0, assignment.find('='))) pointer += c == '.' ? '/' : c;
  return pointer;
}

}  // namespace lp::cli
