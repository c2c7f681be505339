#pragma once
// Writes the current reference solution to a PNG at most once every `every_s` seconds, so the
// artist can watch it converge in any image viewer (the paper's program drew it on screen).
// Rendering and encoding happen on a thread of its own; the optimizer only copies the pattern.
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <thread>

#include "framework/optimize/observer.h"
#include "framework/shape/shape.h"

namespace lp {

class PreviewObserver final : public Observer {
 public:
  PreviewObserver(std::filesystem::path path, const ShapeSet& shapes, double every_s);
  ~PreviewObserver() override;
  void begin(const RunInfo& info, const Pattern& initial) override;
  Action on_iteration(const IterationRecord& record, const Pattern& reference) override;
  void end(const RunSummary& summary, const Pattern& best) override;

 private:
  void worker();
  void stop();
  void write(const Pattern& pattern);

  std::filesystem::path path_;
  const ShapeSet& shapes_;
  double every_s_;
  double last_s_ = -1e300;
  bool changed_ = true;
  std::mutex mutex_;
  std::condition_variable wake_;
  Pattern pending_;
  bool has_pending_ = false, closing_ = false, warned_ = false;
  std::thread thread_;
};

}  // namespace lp
