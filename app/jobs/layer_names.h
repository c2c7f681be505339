#pragma once
// What animate and export say about a layered run's layers.
#include <filesystem>
#include <string>
#include <vector>

#include "app/jobs/job_warnings.h"
#include "framework/track/run_pattern.h"

namespace lp {

// "a, b, c"
std::string names_of(const std::vector<std::string>& names);

// The one warning for a run stopped before some layers, said to `warn`: names them and what `verb`
// (e.g. "animating") goes on with.
void warn_unfinished(const std::filesystem::path& run, const std::vector<RunLayer>& finished,
                     const std::vector<std::string>& unfinished, const char* verb, const WarnFn& warn);

}  // namespace lp
