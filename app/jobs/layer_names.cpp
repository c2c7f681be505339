#include "app/jobs/layer_names.h"

#include <cstdio>

#include "framework/core/error.h"

namespace lp {

std::string names_of(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

void warn_unfinished(const std::filesystem::path& run, const std::vector<RunLayer>& finished,
                     const std::vector<std::string>& unfinished, const char* verb) {
  if (unfinished.empty()) return;
  std::vector<std::string> done;
  for (const auto& l : finished) done.push_back(l.name);
  const std::string what = done.size() > 1 ? "the finished layers (" + names_of(done) + ")" : done.front() + " only";
  std::fprintf(stderr, "%s\n",
               printable("lightplan: warning: " + run.string() + ": layer" + (unfinished.size() > 1 ? "s " : " ") +
                         names_of(unfinished) + " not finished (the run stopped first); " + verb + " " + what)
                   .c_str());
}

}  // namespace lp
