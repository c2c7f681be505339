#include "app/studio/memory_ledger.h"

#include <algorithm>

#include "app/studio/api_error.h"
#include "framework/core/memory_budget.h"

namespace lp::studio {

MemoryLedger::Hold& MemoryLedger::Hold::operator=(Hold&& o) noexcept {
  if (this != &o) {
    release();
    ledger_ = o.ledger_;
    bytes_ = o.bytes_;
    o.ledger_ = nullptr;
  }
  return *this;
}

void MemoryLedger::Hold::release() {
  if (ledger_) ledger_->give_back(bytes_);
  ledger_ = nullptr;
}

MemoryLedger::Hold MemoryLedger::reserve(std::uint64_t bytes, const std::string& what, std::chrono::milliseconds wait) {
  bytes = std::min(bytes, budget_);
  std::unique_lock lock(mutex_);
  if (!freed_.wait_for(lock, wait, [&] { return used_ + bytes <= budget_; }))
    refuse(503, what + " needs about " + format_bytes(bytes) + " of memory: " + format_bytes(used_) +
                    " of the studio's " + format_bytes(budget_) +
                    " (LIGHTPLAN_MEMORY_BUDGET) are in use by other requests and jobs; try again");
  used_ += bytes;
  return Hold(this, bytes);
}

std::uint64_t MemoryLedger::in_use() const {
  std::lock_guard lock(mutex_);
  return used_;
}

void MemoryLedger::give_back(std::uint64_t bytes) {
  {
    std::lock_guard lock(mutex_);
    used_ -= bytes;
  }
  freed_.notify_all();
}

}  // namespace lp::studio
