#include "framework/animate/animator.h"

#include <memory>
#include <optional>
#include <string>
#include <stdexcept>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_pipeline.h>

#include "framework/animate/motion.h"
#include "framework/image/colour.h"
#include "framework/post/composite.h"
#include "framework/render/frame_renderer.h"
#include "framework/render/linear_light.h"

namespace lp {

namespace {
struct Slot {
  long long index = 0;
  std::vector<Pattern> poses;  // one per layer
  Image frame;
  std::vector<std::uint8_t> rgb;
  std::vector<double> z;       // one per layer
};

// The colour every instance of a layer is drawn in, if there is one.
std::optional<Color> single_colour(const AnimationLayer& layer) {
  if (!layer.style.use_instance_colors) return layer.style.foreground;
  const auto& in = layer.pattern->instances;
  if (in.empty()) return Color{0.0f, 0.0f, 0.0f};
  for (const auto& i : in)
    if (i.color != in.front().color) return std::nullopt;
  return in.front().color;
}

bool alpha_only(const AnimationLayer& layer) { return layer.style.blend == Blend::Over && single_colour(layer).has_value(); }
}  // namespace

int layer_blur_channels(const AnimationLayer& layer, std::size_t index) {
  if (index == 0) return 3;
  return alpha_only(layer) ? 1 : 4;
}

AnimationResult run_animation(const AnimationJob& job) {
  if (job.layers.empty()) throw std::invalid_argument("run_animation needs at least one layer");
  for (const auto& l : job.layers)
    if (!l.pattern || !l.shapes) throw std::invalid_argument("run_animation needs each layer's pattern and shapes");
  const std::size_t nl = job.layers.size();
  AnimationResult result;
  result.layer_z.resize(nl);
  if (job.frames <= 0) return result;
  std::vector<std::unique_ptr<Motion>> motions;
  std::vector<std::optional<Color>> uniform(nl);
  std::vector<FrameStyle> styles(nl);  // linear light
  for (std::size_t k = 0; k < nl; ++k) {
    const AnimationLayer& l = job.layers[k];
    Pattern linear = *l.pattern;
    to_linear_light(linear);
    motions.push_back(std::make_unique<Motion>(linear, l.motion, job.frames));
    styles[k] = to_linear_light(l.style);
    if (k > 0 && alpha_only(l)) uniform[k] = srgb_to_linear(*single_colour(l));
  }
  bool any_fidelity = false;
  for (const auto& l : job.layers) any_fidelity = any_fidelity || l.fidelity;
  FrameRenderer renderer;
  Image layer_image;  // the render stage is serial, so one buffer serves every frame
  const int tokens = std::max(1, job.tokens);
  std::vector<std::unique_ptr<Slot>> slots;
  for (int k = 0; k < tokens; ++k) {
    slots.push_back(std::make_unique<Slot>());
    slots.back()->poses.resize(nl);
    slots.back()->z.assign(nl, 0.0);
  }
  // Each frame's z is scored by whichever thread runs it: per-thread scratches of the first
  // layer's objective (every layer's is a MeanAbsDifference, whose scratch fits any of them).
  const Objective* any_objective = nullptr;
  for (const auto& l : job.layers)
    if (l.fidelity) any_objective = l.fidelity;
  tbb::enumerable_thread_specific<std::unique_ptr<ObjectiveScratch>> scratch(
      [&] { return any_objective ? any_objective->make_scratch() : nullptr; });
  if (any_fidelity) result.z.reserve(static_cast<std::size_t>(std::min<long long>(job.frames, 1 << 20)));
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
    for (std::size_t k = 0; k < nl; ++k) motions[k]->next(s->poses[k]);
    return s;
  });
  auto render = tbb::make_filter<Slot*, Slot*>(tbb::filter_mode::serial_in_order, [&](Slot* s) {
    const AnimationLayer& first = job.layers.front();
    renderer.render(s->poses[0], *first.shapes, styles[0], s->frame);
    if (first.blur) first.blur->apply(s->frame);
    for (std::size_t k = 1; k < nl; ++k) {
      const AnimationLayer& l = job.layers[k];
      if (uniform[k]) {
        renderer.coverage(s->poses[k], *l.shapes, l.style.subsamples, layer_image, l.style.opacity);
        if (l.blur) l.blur->apply(layer_image);
        composite_alpha_over(s->frame, layer_image, *uniform[k]);
      } else {
        renderer.render_premultiplied(s->poses[k], *l.shapes, styles[k], layer_image);
        if (l.blur) l.blur->apply(layer_image);
        composite_premultiplied(s->frame, layer_image, l.style.blend);
      }
    }
    return s;
  });
  auto finish = tbb::make_filter<Slot*, Slot*>(tbb::filter_mode::parallel, [&](Slot* s) {
    for (std::size_t k = 0; k < nl; ++k)
      if (job.layers[k].fidelity) s->z[k] = job.layers[k].fidelity->evaluate(s->poses[k], *scratch.local());
    if (job.sequence) job.sequence->write(s->index, s->frame);
    if (job.video) to_rgb8(s->frame, s->rgb);
    return s;
  });
  auto deliver = tbb::make_filter<Slot*, void>(tbb::filter_mode::serial_in_order, [&](Slot* s) {
    if (job.video) job.video->write(s->rgb.data());
    if (any_fidelity) {
      double sum = 0.0;
      int n = 0;
      for (std::size_t k = 0; k < nl; ++k)
        if (job.layers[k].fidelity) result.layer_z[k].push_back(s->z[k]), sum += s->z[k], ++n;
      result.z.push_back(sum / n);
    }
    if (job.on_frame) job.on_frame(s->index, s->frame);
    result.frames = s->index + 1;
    if (job.progress) job.progress(result.frames);
  });
  tbb::parallel_pipeline(static_cast<std::size_t>(tokens), pose & render & finish & deliver);
  return result;
}

}  // namespace lp
