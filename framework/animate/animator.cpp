#include "framework/animate/animator.h"

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <stdexcept>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_pipeline.h>

#include "framework/animate/motion.h"
#include "framework/image/colour.h"
#include "framework/objective/mean_abs_difference.h"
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
  std::vector<std::uint8_t> mask;  // with fidelity: the binary coverage of every layer's pose
};

// The fraction of pixels where two masks differ.
double changed_fraction(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) {
  std::size_t n = 0;
  for (std::size_t i = 0; i < a.size(); ++i) n += a[i] != b[i];
  return a.empty() ? 0.0 : static_cast<double>(n) / static_cast<double>(a.size());
}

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
  // Each frame's z is scored by whichever thread runs it: per-thread scratches of each layer's
  // objective, and a rasterizer's for the visible motion's masks.
  struct Scratch {
    std::vector<std::unique_ptr<ObjectiveScratch>> objective;
    RasterScratch raster;
    std::vector<std::uint8_t> layer_mask;
  };
  tbb::enumerable_thread_specific<Scratch> scratch([&] {
    Scratch s;
    for (const auto& l : job.layers) s.objective.push_back(l.fidelity ? l.fidelity->make_scratch() : nullptr);
    return s;
  });
  if (any_fidelity) {
    const auto reserve = static_cast<std::size_t>(std::min<long long>(job.frames, 1 << 20));
    result.z.reserve(reserve);
    result.motion.reserve(reserve);
  }
  std::vector<std::uint8_t> previous_mask, first_mask;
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
    Scratch& sc = scratch.local();
    for (std::size_t k = 0; k < nl; ++k)
      if (job.layers[k].fidelity) s->z[k] = job.layers[k].fidelity->evaluate(s->poses[k], *sc.objective[k]);
    if (any_fidelity)
      for (std::size_t k = 0; k < nl; ++k) {
        sc.layer_mask = render_mask(s->poses[k], *job.layers[k].shapes, sc.raster);
        if (k == 0) s->mask.swap(sc.layer_mask);
        else
          for (std::size_t i = 0; i < s->mask.size(); ++i) s->mask[i] |= sc.layer_mask[i];
      }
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
      result.motion.push_back(s->index == 0 ? std::numeric_limits<double>::quiet_NaN() : changed_fraction(previous_mask, s->mask));
      if (s->index == 0) first_mask = s->mask;
      previous_mask.swap(s->mask);
    }
    if (job.on_frame) job.on_frame(s->index, s->frame);
    result.frames = s->index + 1;
    if (job.progress) job.progress(result.frames);
  });
  tbb::parallel_pipeline(static_cast<std::size_t>(tokens), pose & render & finish & deliver);
  if (any_fidelity && job.loop && result.frames == job.frames && result.frames > 1)
    result.motion.front() = changed_fraction(previous_mask, first_mask);  // the loop's last frame to its first
  return result;
}

}  // namespace lp
