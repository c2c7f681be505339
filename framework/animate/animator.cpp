#include "framework/animate/animator.h"

#include <memory>
#include <stdexcept>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_pipeline.h>

#include "framework/animate/motion.h"
#include "framework/render/frame_renderer.h"

namespace lp {

namespace {
struct Slot {
  long long index = 0;
  Pattern pose;
  Image frame;
  std::vector<std::uint8_t> rgb;
  double z = 0.0;
};
}  // namespace

AnimationResult run_animation(const AnimationJob& job) {
  if (!job.pattern || !job.shapes) throw std::invalid_argument("run_animation needs a pattern and its shapes");
  AnimationResult result;
  if (job.frames <= 0) return result;
  Motion motion(*job.pattern, job.motion);
  FrameRenderer renderer;
  const int tokens = std::max(1, job.tokens);
  std::vector<std::unique_ptr<Slot>> slots;
  for (int k = 0; k < tokens; ++k) slots.push_back(std::make_unique<Slot>());
  tbb::enumerable_thread_specific<Scratch> scratch;
  if (job.fidelity) result.z.reserve(static_cast<std::size_t>(std::min<long long>(job.frames, 1 << 20)));
  long long next = 0;

  auto pose = tbb::make_filter<void, Slot*>(tbb::filter_mode::serial_in_order, [&](tbb::flow_control& fc) -> Slot* {
    if (next >= job.frames || (job.stop_requested && job.stop_requested())) {
      result.stopped = next < job.frames;
      fc.stop();
      return nullptr;
    }
    // A slot returns to use only after its previous frame left the last stage: at most
    // `tokens` frames are in flight, and slots are handed out round robin.
    Slot* s = slots[static_cast<std::size_t>(next % tokens)].get();
    s->index = next++;
    motion.next(s->pose);
    return s;
  });
  auto render = tbb::make_filter<Slot*, Slot*>(tbb::filter_mode::serial_in_order, [&](Slot* s) {
    renderer.render(s->pose, *job.shapes, job.style, s->frame);
    if (job.blur) job.blur->apply(s->frame);
    return s;
  });
  auto finish = tbb::make_filter<Slot*, Slot*>(tbb::filter_mode::parallel, [&](Slot* s) {
    if (job.fidelity) s->z = job.fidelity->evaluate(s->pose, scratch.local());
    if (job.sequence) job.sequence->write(s->index, s->frame);
    if (job.video) to_rgb8(s->frame, s->rgb);
    return s;
  });
  auto deliver = tbb::make_filter<Slot*, void>(tbb::filter_mode::serial_in_order, [&](Slot* s) {
    if (job.video) job.video->write(s->rgb.data());
    if (job.fidelity) result.z.push_back(s->z);
    if (job.on_frame) job.on_frame(s->index, s->frame);
    result.frames = s->index + 1;
    if (job.progress) job.progress(result.frames);
  });
  tbb::parallel_pipeline(static_cast<std::size_t>(tokens), pose & render & finish & deliver);
  return result;
}

}  // namespace lp
