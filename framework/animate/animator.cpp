#include "framework/animate/animator.h"

#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <stdexcept>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_pipeline.h>

#include "framework/animate/flicker_bound.h"
#include "framework/animate/motion.h"
#include "framework/image/colour.h"
#include "framework/objective/mean_abs_difference.h"  // render_mask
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
  std::vector<double> z;           // one per layer
  std::vector<std::uint8_t> mask;  // with fidelity: the binary coverage of every layer's pose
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

bool alpha_only(const AnimationLayer& layer) {
  return layer.style.blend == Blend::Over && single_colour(layer).has_value();
}
}  // namespace

int layer_blur_channels(const AnimationLayer& layer, std::size_t index) {
  if (index == 0) return 3;
  return alpha_only(layer) ? 1 : 4;
}

namespace {
// One animation in flight: each layer's motion and style prepared once, then a four-stage TBB
// pipeline (pose, render, finish, deliver) over at most `tokens` frames at a time.
class AnimationRun {
 public:
  explicit AnimationRun(const AnimationJob& job) : job_(job), nl_(job.layers.size()), tokens_(std::max(1, job.tokens)) {
    result_.layer_z.resize(nl_);
    prepare_layers();
    for (const auto& l : job_.layers) any_fidelity_ = any_fidelity_ || l.fidelity;
    for (int k = 0; k < tokens_; ++k) {
      slots_.push_back(std::make_unique<Slot>());
      slots_.back()->poses.resize(nl_);
      slots_.back()->z.assign(nl_, 0.0);
    }
    if (any_fidelity_) {
      const auto reserve = static_cast<std::size_t>(std::min<long long>(job_.frames, 1 << 20));
      result_.z.reserve(reserve);
      result_.motion.reserve(reserve);
    }
  }

  AnimationResult run() {
    auto pose = tbb::make_filter<void, Slot*>(tbb::filter_mode::serial_in_order,
                                              [&](tbb::flow_control& fc) { return this->pose(fc); });
    auto render =
        tbb::make_filter<Slot*, Slot*>(tbb::filter_mode::serial_in_order, [&](Slot* s) { return this->render(s); });
    auto finish = tbb::make_filter<Slot*, Slot*>(tbb::filter_mode::parallel, [&](Slot* s) { return this->finish(s); });
    auto deliver = tbb::make_filter<Slot*, void>(tbb::filter_mode::serial_in_order, [&](Slot* s) { this->deliver(s); });
    tbb::parallel_pipeline(static_cast<std::size_t>(tokens_), pose & render & finish & deliver);
    if (any_fidelity_ && job_.loop && result_.frames == job_.frames && result_.frames > 1) {
      const MaskChange c = change_of(previous_mask_, first_mask_);  // the loop's last frame to its first
      result_.motion.front() = c.fraction;
      if (flicker_weights_) result_.flicker.front() = c.flicker;
    }
    if (flicker_weights_) result_.z_flicker_bound = flicker_bound(result_.flicker, flicker_lower_bound_);
    return std::move(result_);
  }

 private:
  // Each frame's z is scored by whichever thread runs it: per-thread scratches of each layer's
  // objective, and a rasterizer's for the visible motion's masks.
  struct Scratch {
    std::vector<std::unique_ptr<ObjectiveScratch>> objective;
    RasterScratch raster;
    std::vector<std::uint8_t> layer_mask;
  };

  void prepare_layers() {
    // The flicker bound is about one binary render scored pixel by pixel: one layer, mean_abs.
    if (nl_ == 1 && job_.layers.front().fidelity) {
      const Objective& m = *job_.layers.front().fidelity;
      flicker_weights_ = m.binary_pixel_weights();
      flicker_divisor_ = m.z_divisor();
      flicker_lower_bound_ = m.lower_bound();
    }
    uniform_.resize(nl_);
    styles_.resize(nl_);
    for (std::size_t k = 0; k < nl_; ++k) {
      const AnimationLayer& l = job_.layers[k];
      Pattern linear = *l.pattern;
      to_linear_light(linear);
      motions_.push_back(std::make_unique<Motion>(linear, l.motion, job_.frames));
      styles_[k] = to_linear_light(l.style);
      if (k > 0 && alpha_only(l)) uniform_[k] = srgb_to_linear(*single_colour(l));
    }
  }

  Slot* pose(tbb::flow_control& fc) {
    if (next_ >= job_.frames || (job_.stop_requested && job_.stop_requested())) {
      result_.stopped = next_ < job_.frames;
      fc.stop();
      return nullptr;
    }
    // A slot returns to use only after its previous frame left the last stage: at most
    // `tokens` frames are in flight, and slots are handed out round robin.
    Slot* s = slots_[static_cast<std::size_t>(next_ % tokens_)].get();
    s->index = next_++;
    for (std::size_t k = 0; k < nl_; ++k) motions_[k]->next(s->poses[k]);
    return s;
  }

  // Serial: one layer buffer and one renderer serve every frame.
  Slot* render(Slot* s) {
    if (job_.binary_frames) return s;  // finish() draws the frame from the masks
    const AnimationLayer& first = job_.layers.front();
    renderer_.render(s->poses[0], *first.shapes, styles_[0], s->frame);
    if (first.blur) first.blur->apply(s->frame);
    for (std::size_t k = 1; k < nl_; ++k) {
      const AnimationLayer& l = job_.layers[k];
      if (uniform_[k]) {
        renderer_.coverage(s->poses[k], *l.shapes, l.style.subsamples, layer_image_, l.style.opacity);
        if (l.blur) l.blur->apply(layer_image_);
        composite_alpha_over(s->frame, layer_image_, *uniform_[k]);
      } else {
        renderer_.render_premultiplied(s->poses[k], *l.shapes, styles_[k], layer_image_);
        if (l.blur) l.blur->apply(layer_image_);
        composite_premultiplied(s->frame, layer_image_, l.style.blend);
      }
    }
    return s;
  }

  Slot* finish(Slot* s) {
    Scratch& sc = scratch_.local();
    for (std::size_t k = 0; k < nl_; ++k)
      if (job_.layers[k].fidelity) s->z[k] = job_.layers[k].fidelity->evaluate(s->poses[k], *sc.objective[k]);
    if (any_fidelity_ || job_.binary_frames)
      for (std::size_t k = 0; k < nl_; ++k) {
        sc.layer_mask = render_mask(s->poses[k], *job_.layers[k].shapes, sc.raster);
        if (k == 0) s->mask.swap(sc.layer_mask);
        else
          for (std::size_t i = 0; i < s->mask.size(); ++i) s->mask[i] |= sc.layer_mask[i];
      }
    if (job_.binary_frames) binary_frame(s->mask, s->frame);
    if (job_.sequence) job_.sequence->write(s->index, s->frame);
    if (job_.video) to_rgb8(s->frame, s->rgb);
    return s;
  }

  void deliver(Slot* s) {
    if (job_.video) job_.video->write(s->rgb.data());
    if (any_fidelity_) {
      double sum = 0.0;
      int n = 0;
      for (std::size_t k = 0; k < nl_; ++k)
        if (job_.layers[k].fidelity) result_.layer_z[k].push_back(s->z[k]), sum += s->z[k], ++n;
      result_.z.push_back(sum / n);
      constexpr double kNone = std::numeric_limits<double>::quiet_NaN();
      const MaskChange c = s->index == 0 ? MaskChange{kNone, kNone} : change_of(previous_mask_, s->mask);
      result_.motion.push_back(c.fraction);
      if (flicker_weights_) result_.flicker.push_back(c.flicker);
      if (s->index == 0) first_mask_ = s->mask;
      previous_mask_.swap(s->mask);
    }
    if (job_.on_frame) job_.on_frame(s->index, s->frame);
    result_.frames = s->index + 1;
    if (job_.progress) job_.progress(result_.frames);
  }

  void binary_frame(const std::vector<std::uint8_t>& mask, Image& frame) const {
    const Pattern& p = *job_.layers.front().pattern;
    if (frame.width != p.width || frame.height != p.height || frame.channels != 3) frame = Image(p.width, p.height, 3);
    for (std::size_t i = 0; i < mask.size(); ++i)
      frame.data[3 * i] = frame.data[3 * i + 1] = frame.data[3 * i + 2] = mask[i] ? 1.0f : 0.0f;
  }

  // The visible motion and, under mean_abs, the flicker cost of one pair of masks: one pass.
  MaskChange change_of(const std::vector<std::uint8_t>& a, const std::vector<std::uint8_t>& b) const {
    return mask_change(a, b, flicker_weights_, flicker_divisor_);
  }

  const AnimationJob& job_;
  const std::size_t nl_;
  const int tokens_;
  AnimationResult result_;
  std::vector<std::unique_ptr<Motion>> motions_;
  std::vector<std::optional<Color>> uniform_;
  std::vector<FrameStyle> styles_;  // linear light
  bool any_fidelity_ = false;
  const std::vector<std::int32_t>* flicker_weights_ = nullptr;
  double flicker_divisor_ = 1.0, flicker_lower_bound_ = 0.0;
  FrameRenderer renderer_;
  Image layer_image_;
  std::vector<std::unique_ptr<Slot>> slots_;
  tbb::enumerable_thread_specific<Scratch> scratch_{[this] {
    Scratch s;
    for (const auto& l : job_.layers) s.objective.push_back(l.fidelity ? l.fidelity->make_scratch() : nullptr);
    return s;
  }};
  std::vector<std::uint8_t> previous_mask_, first_mask_;
  long long next_ = 0;
};
}  // namespace

AnimationResult run_animation(const AnimationJob& job) {
  if (job.layers.empty()) throw std::invalid_argument("run_animation needs at least one layer");
  for (const auto& l : job.layers)
    if (!l.pattern || !l.shapes) throw std::invalid_argument("run_animation needs each layer's pattern and shapes");
  if (job.frames <= 0) {
    AnimationResult result;
    result.layer_z.resize(job.layers.size());
    return result;
  }
  return AnimationRun(job).run();
}

}  // namespace lp
