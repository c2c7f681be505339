#pragma once
// One memory budget for the whole studio (issue #29, item 9): each request checked its own input
// against the budget, so six concurrent 8192x8192 guides took 3.3 GB. A request or job reserves
// what it will allocate before it does; one that would pass the budget waits for others to finish
// (a job does not wait), then gets a 503 saying what holds the memory.
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <string>

namespace lp::studio {

class MemoryLedger {
 public:
  explicit MemoryLedger(std::uint64_t budget) : budget_(budget) {}

  // Released when destroyed (movable, so a job's thread can keep it).
  class Hold {
   public:
    Hold() = default;
    Hold(MemoryLedger* ledger, std::uint64_t bytes) : ledger_(ledger), bytes_(bytes) {}
    Hold(Hold&& o) noexcept : ledger_(o.ledger_), bytes_(o.bytes_) { o.ledger_ = nullptr; }
    Hold& operator=(Hold&& o) noexcept;
    ~Hold() { release(); }
    void release();

   private:
    MemoryLedger* ledger_ = nullptr;
    std::uint64_t bytes_ = 0;
  };

  // Reserves `bytes` (at most the whole budget: a larger input is its reader's to refuse), waiting
  // up to `wait` for room; ApiError 503 "<what> needs about X of memory: Y of the studio's Z are
  // in use by other requests and jobs; try again" otherwise.
  Hold reserve(std::uint64_t bytes, const std::string& what, std::chrono::milliseconds wait);
  std::uint64_t in_use() const;
  std::uint64_t budget() const { return budget_; }

 private:
  void give_back(std::uint64_t bytes);
  const std::uint64_t budget_;
  mutable std::mutex mutex_;
  std::condition_variable freed_;
  std::uint64_t used_ = 0;
};

}  // namespace lp::studio
