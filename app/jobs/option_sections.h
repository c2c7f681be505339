#pragma once
// Every section of a config's options, in one list, for `lightplan options`, the docs and the
// studio: the root and its guide, stop and track blocks (framework/optimize), the strategies
// (strategies/registry.h), animation, frames, blur and export. Each comes from the describe()
// its reader uses, so the listing is what the readers accept.
#include <string>
#include <vector>

#include "framework/core/option_spec.h"

namespace lp {

const std::vector<SectionSpec>& option_sections();

// The sections `id` names: that id, or every section under it ("strategy": every strategy/...).
// An id that names none is an InputError listing the known ones.
std::vector<SectionSpec> select_sections(const std::vector<std::string>& ids);

// A default for people: numbers in the shortest form, strings and lists as JSON, "-" for none.
std::string default_text(const OptionSpec& o);
// "[1, 4096]", "one of: a, b", "" for none.
std::string range_column(const OptionSpec& o);
// The help, with the note and what leaving the key out means.
std::string help_column(const OptionSpec& o);

// The listing as a readable table, and as the Markdown of docs/options.md.
std::string options_table(const std::vector<SectionSpec>& sections);
std::string options_markdown(const std::vector<SectionSpec>& sections);

}  // namespace lp
