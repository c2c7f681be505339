#pragma once
// Poses, renders, scores and writes an animation's frames as a small pipeline, so that frame
// n + 1 renders while frame n is written and encoded:
//   pose (serial, in order: the oscillators integrate through time)
//   -> render (serial, in order; the renderer itself splits the frame into bands over threads),
//      then the optional soft-shadow blur (here because SoftShadowBlur::apply must not run on two
//      frames at once; it is parallel inside); for a layered scene, each later layer is rendered
//      on its own, blurred with its own kernel and composited over the frame in order
//   -> score against the guide, write the sequence file, convert to 8-bit (parallel)
//   -> feed the video, record z, report progress (serial, in order)
// Frames are linear light (framework/render/linear_light.h): the layers' colours, display values
// like every colour in a config or pattern, are decoded once before the first frame, and on_frame,
// the sequence and the video get linear frames (the writers encode them for their formats).
// At most `tokens` frames are in flight, each in its own preallocated slot, so memory depends on
// the frame size and not on the frame count. Every stage is deterministic: the same seed gives
// the same frames and z values whatever the thread count.
#include <cstdint>
#include <functional>
#include <optional>
#include <vector>

#include "framework/animate/animation_options.h"
#include "framework/animate/frame_options.h"
#include "framework/image/image.h"
#include "framework/objective/objective.h"
#include "framework/pattern/pattern.h"
#include "framework/post/blur.h"
#include "framework/post/frame_writer.h"
#include "framework/post/video_writer.h"
#include "framework/shape/shape.h"

namespace lp {

// One layer of the scene; a scene without layers is one of them.
struct AnimationLayer {
  AnimationLayer() = default;
  AnimationLayer(const Pattern* p, const ShapeSet* s, AnimationOptions m = {}, FrameStyle st = {},
                 const Objective* f = nullptr, SoftShadowBlur* b = nullptr)
      : pattern(p), shapes(s), motion(m), style(st), fidelity(f), blur(b) {}
  const Pattern* pattern = nullptr;  // coloured already (apply_colors), display values
  const ShapeSet* shapes = nullptr;
  AnimationOptions motion;
  FrameStyle style;                     // the first layer's background is the frame's; later layers' are not used
  const Objective* fidelity = nullptr;  // optional: z of every frame (of the sharp pose, binary)
  SoftShadowBlur* blur = nullptr;       // optional, made for layer_blur_channels() channels
};

// Later layers are composited by their style's blend ("over": frame * (1 - alpha) + colour;
// "add": frame + colour) after their own blur, which is what a light or shadow made by
// that layer alone would look like: blurring a shadow mask's layers separately and multiplying
// them is how two leaf canopies at different heights shade the ground.
//   first layer:                     rendered onto the background, 3 channels blurred;
//   later layer of one colour, over: its alpha alone (colour * alpha is exact), 1 channel;
//   any other later layer:           premultiplied colour and alpha, 4 channels.
int layer_blur_channels(const AnimationLayer& layer, std::size_t index);

struct AnimationJob {
  std::vector<AnimationLayer> layers;  // composited in order, the first at the bottom
  long long frames = 0;
  const FrameWriter* sequence = nullptr;                              // optional
  VideoWriter* video = nullptr;                                       // optional
  std::function<bool()> stop_requested;                               // polled before each new frame
  std::function<void(long long done)> progress;                       // after each finished frame, in order
  std::function<void(long long index, const Image& frame)> on_frame;  // in order (tests, previews)
  int tokens = 2;     // frames in flight: 2 already overlaps rendering with writing; each costs a frame of memory
  bool loop = false;  // the motion is periodic over `frames` (the visible motion of frame 0 then wraps)
  // Frames are the layers' binary coverage, white on black: the masks the visible motion is
  // counted on (render --binary of each pose), instead of the styled, antialiased render; no blur.
  bool binary_frames = false;
};

struct AnimationResult {
  long long frames = 0;                      // finished frames
  bool stopped = false;                      // stop_requested said yes before `frames` were done
  std::vector<double> z;                     // per finished frame: the mean over the layers with a fidelity objective
  std::vector<std::vector<double>> layer_z;  // per layer (empty for a layer without one), per frame
  // With a fidelity objective, the visible motion: per finished frame, the fraction of pixels
  // whose binary coverage (any layer's) differs from the frame before; frame 0 compares with the
  // last frame when the sequence is a finished loop, else it is NaN.
  std::vector<double> motion;
  // With one layer scored by mean_abs: per finished frame, the visible motion weighted by what a
  // change costs there (flicker_bound.h; NaN where motion is); empty otherwise.
  std::vector<double> flicker;
  std::optional<double> z_flicker_bound;  // from `flicker`, once the loop has finished
};

AnimationResult run_animation(const AnimationJob& job);

}  // namespace lp
