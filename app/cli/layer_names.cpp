#include "app/cli/layer_names.h"

#include <cstdio>

namespace lp::cli {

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
  std::fprintf(stderr, "lightplan: warning: %s: layer%s %s not finished (the run stopped first); %s %s\n", run.c_str(),
               unfinished.size() > 1 ? "s" : "", names_of(unfinished).c_str(), verb, what.c_str());
}

}  // namespace lp::cli
