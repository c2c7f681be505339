#include "app/jobs/layer_names.h"

namespace lp {

std::string names_of(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

void warn_unfinished(const std::filesystem::path& run, const std::vector<RunLayer>& finished,
                     const std::vector<std::string>& unfinished, const char* verb, const WarnFn& warn) {
  if (unfinished.empty()) return;
  std::vector<std::string> done;
  for (const auto& l : finished) done.push_back(l.name);
  const std::string what = done.size() > 1 ? "the finished layers (" + names_of(done) + ")" : done.front() + " only";
  warn(run.string() + ": layer" + (unfinished.size() > 1 ? "s " : " ") + names_of(unfinished) +
       " not finished (the run stopped first); " + verb + " " + what);
}

}  // namespace lp
