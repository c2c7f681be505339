#pragma once
// The memory budget every input-size limit derives from (docs/limits.md). A limit is checked on
// what an input declares (a header, a file size, a count) before the memory it would need is
// allocated, and its message says what was asked, what it would cost and the budget:
//   "big.png: 16384x16384 pixels with 4 channels need about 7.0 GiB to read as a guide, more than
//    the memory budget of 1.5 GiB (LIGHTPLAN_MEMORY_BUDGET, docs/limits.md)"
// The budget is LIGHTPLAN_MEMORY_BUDGET ("4G", "1536M", "800000000"; K, M, G, T are powers of
// 1024) or kDefaultMemoryBudget. Each limit is the budget over what one unit of that input costs
// at its peak (a pixel, an instance, a triangle, a byte of JSON), so an input at its limit keeps
// the process within the budget plus its own libraries and threads (about 150 MB): under 2 GB at
// the default. Inputs near several limits at once add up.
#include <cstdint>
#include <string>

namespace lp {

inline constexpr std::uint64_t kDefaultMemoryBudget = std::uint64_t{1536} << 20;

// The budget in bytes, read from the environment on first use. A malformed or out-of-range
// LIGHTPLAN_MEMORY_BUDGET is an InputError naming the variable.
std::uint64_t memory_budget();

// Parses a size like "4G", "1536M", "1.5G" or "800000000"; InputError naming `source` otherwise.
// Sizes below 64 MiB or above 1 TiB are refused: no command fits in less, and above that the
// limits would overflow the per-side caps anyway.
std::uint64_t parse_memory_size(const std::string& text, const std::string& source);

// "1.5 GiB", "96 MiB", "512 bytes": how limits and costs are quoted.
std::string format_bytes(std::uint64_t bytes);

// Fails with InputError "<where>: <what> about <bytes> <purpose>, more than the memory budget of
// <limit> (LIGHTPLAN_MEMORY_BUDGET, docs/limits.md)" when bytes > limit (0: memory_budget()).
void check_memory(std::uint64_t bytes, const std::string& where, const std::string& what, const std::string& purpose,
                  std::uint64_t limit = 0);

// What a render size costs per pixel at its peak, measured per command (docs/limits.md gives the
// measurements): optimize 64 (local_search's reference state), render 24, score 32 (the paper's z
// and the default objective's, density with its halftone), animate 48, animate with soft shadows 54.
inline constexpr std::uint64_t kOptimizeBytesPerPixel = 80;
inline constexpr std::uint64_t kRenderBytesPerPixel = 32;
inline constexpr std::uint64_t kScoreBytesPerPixel = 40;
inline constexpr std::uint64_t kAnimateBytesPerPixel = 64;  // animate, with or without blur
inline constexpr std::uint64_t kReplayBytesPerPixel = 40;   // replay's frame, layer and RGB (ffmpeg's apart)

// Refuses a render size whose pixels at `bytes_per_pixel` exceed the budget: "<where> = WxH:
// 201326592 pixels need about 6.0 GiB to render, more than ...". Checked before the guide is
// resampled to it or any frame allocated.
void check_render_memory(long long width, long long height, std::uint64_t bytes_per_pixel, const std::string& where);

// What the program is doing, for the one line a std::bad_alloc becomes in main ("lightplan:
// error: out of memory while reading the pattern p.json"). Scopes nest; the innermost one that an
// exception leaves is the one reported. Setting one allocates its text; leaving one never does.
class Activity {
 public:
  explicit Activity(std::string what);
  ~Activity();
  Activity(const Activity&) = delete;
  Activity& operator=(const Activity&) = delete;

  // The activity the last exception left (innermost first), or the innermost open one, or
  // "running lightplan"; for main's out-of-memory line.
  static std::string failed();

 private:
  std::string what_;
  int uncaught_;
  Activity* outer_;
};

}  // namespace lp
