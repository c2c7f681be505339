#include "framework/track/preview_observer.h"

#include <cstdio>
#include <exception>

#include "framework/core/error.h"
#include "framework/image/image_io.h"
#include "framework/render/frame_renderer.h"

namespace lp {

PreviewObserver::PreviewObserver(std::filesystem::path path, const ShapeSet& shapes, double every_s)
    : path_(std::move(path)), shapes_(shapes), every_s_(every_s) {}

PreviewObserver::~PreviewObserver() { stop(); }

void PreviewObserver::begin(const RunInfo&, const Pattern& initial) {
  thread_ = std::thread([this] { worker(); });
  on_iteration(IterationRecord{}, initial);
}

Action PreviewObserver::on_iteration(const IterationRecord& r, const Pattern& reference) {
  changed_ = changed_ || r.accepted;
  if (!changed_ || r.wall_s - last_s_ < every_s_) return Action::Continue;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (has_pending_) return Action::Continue;  // the last one is still being written
    pending_ = reference;
    has_pending_ = true;
  }
  wake_.notify_one();
  last_s_ = r.wall_s;
  changed_ = false;
  return Action::Continue;
}

void PreviewObserver::end(const RunSummary&, const Pattern& best) {
  stop();
  write(best);
}

void PreviewObserver::stop() {
  if (!thread_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  wake_.notify_one();
  thread_.join();
}

void PreviewObserver::write(const Pattern& pattern) {
  try {
    FrameStyle style;
    style.use_instance_colors = false;  // what the optimizer sees: white on black
    FrameRenderer renderer;
    Image image;
    renderer.render(pattern, shapes_, style, image);
    write_image(path_, image);
  } catch (const std::exception& e) {
    if (!warned_)
      std::fprintf(stderr, "lightplan: warning: preview %s\n", printable(path_.string() + ": " + e.what()).c_str());
    warned_ = true;
  }
}

void PreviewObserver::worker() {
  while (true) {
    Pattern p;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return closing_ || has_pending_; });
      if (closing_) return;
      p = std::move(pending_);
    }
    write(p);
    std::lock_guard<std::mutex> lock(mutex_);
    has_pending_ = false;
  }
}

}  // namespace lp
