#include "framework/core/memory_budget.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <mutex>

#include "framework/core/error.h"

namespace lp {

namespace {

constexpr std::uint64_t kMinBudget = std::uint64_t{64} << 20;
constexpr std::uint64_t kMaxBudget = std::uint64_t{1} << 40;

thread_local Activity* t_innermost = nullptr;
std::mutex g_failed_mutex;
std::string g_failed;  // the activity the last exception left; moved in, never copied

}  // namespace

std::uint64_t parse_memory_size(const std::string& text, const std::string& source) {
  const std::string expected = "'" + text + "': expected a size like 4G, 1536M or 800000000 (bytes), within [64M, 1T]";
  if (text.empty()) fail_input(source, expected);
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  std::string unit(end);
  if (end == text.c_str() || !std::isfinite(v) || v <= 0) fail_input(source, expected);
  double scale = 1;
  if (unit.size() == 2 && (unit[1] == 'B' || unit[1] == 'b')) unit.pop_back();  // "4GB" reads as 4G
  if (unit.size() > 1) fail_input(source, expected);
  switch (unit.empty() ? '\0' : unit[0]) {
    case '\0':
      break;
    case 'k':
    case 'K':
      scale = 1024.0;
      break;
    case 'm':
    case 'M':
      scale = 1024.0 * 1024;
      break;
    case 'g':
    case 'G':
      scale = 1024.0 * 1024 * 1024;
      break;
    case 't':
    case 'T':
      scale = 1024.0 * 1024 * 1024 * 1024;
      break;
    default:
      fail_input(source, expected);
  }
  const double bytes = v * scale;
  if (bytes < static_cast<double>(kMinBudget) || bytes > static_cast<double>(kMaxBudget)) fail_input(source, expected);
  return static_cast<std::uint64_t>(bytes);
}

std::uint64_t memory_budget() {
  static const std::uint64_t budget = [] {
    const char* env = std::getenv("LIGHTPLAN_MEMORY_BUDGET");
    if (!env || !*env) return kDefaultMemoryBudget;
    return parse_memory_size(env, "LIGHTPLAN_MEMORY_BUDGET");
  }();
  return budget;
}

std::string format_bytes(std::uint64_t bytes) {
  static const char* const units[] = {"KiB", "MiB", "GiB", "TiB"};
  if (bytes < 1024) return std::to_string(bytes) + " bytes";
  double v = static_cast<double>(bytes);
  int u = -1;
  while (v >= 1024 && u < 3) v /= 1024, ++u;
  char buf[32];
  std::snprintf(buf, sizeof buf, v < 10 ? "%.1f %s" : "%.0f %s", v, units[u]);
  return buf;
}

void check_memory(std::uint64_t bytes, const std::string& where, const std::string& what, const std::string& purpose,
                  std::uint64_t limit) {
  if (limit == 0) limit = memory_budget();
  if (bytes <= limit) return;
  fail_input(where, what + " about " + format_bytes(bytes) + " " + purpose + ", more than the memory budget of " +
                        format_bytes(limit) + " (LIGHTPLAN_MEMORY_BUDGET, docs/limits.md)");
}

void check_render_memory(long long width, long long height, std::uint64_t bytes_per_pixel, const std::string& where) {
  const auto pixels =
      static_cast<std::uint64_t>(std::max(0LL, width)) * static_cast<std::uint64_t>(std::max(0LL, height));
  check_memory(pixels * bytes_per_pixel, where + " = " + std::to_string(width) + "x" + std::to_string(height),
               std::to_string(pixels) + " pixels need", "to render");
}

Activity::Activity(std::string what)
    : what_(std::move(what)), uncaught_(std::uncaught_exceptions()), outer_(t_innermost) {
  t_innermost = this;
  // A new activity means whatever an earlier exception left was handled.
  std::lock_guard<std::mutex> lock(g_failed_mutex);
  g_failed.clear();
}

Activity::~Activity() {
  t_innermost = outer_;
  if (std::uncaught_exceptions() <= uncaught_) return;
  // An exception is leaving this scope. The innermost scope it leaves comes first, and the outer
  // ones must not overwrite it: they see a non-empty g_failed. Moving a string never allocates.
  std::lock_guard<std::mutex> lock(g_failed_mutex);
  if (g_failed.empty()) g_failed = std::move(what_);
}

std::string Activity::failed() {
  std::lock_guard<std::mutex> lock(g_failed_mutex);
  std::string s = std::move(g_failed);
  g_failed.clear();
  if (s.empty() && t_innermost) s = t_innermost->what_;
  return s.empty() ? std::string("running lightplan") : s;
}

}  // namespace lp
