// Speed of the soft-shadow blur (issue #6): a 1920x1080 frame, disk of radius 25 px, against
// direct spatial convolution at the same radius; and a full animation frame (500 instances,
// rendered then blurred).
#include <benchmark/benchmark.h>

#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "benchmarks/workloads.h"
#include "framework/core/rng.h"
#include "framework/post/blur.h"
#include "framework/post/blur_reference.h"
#include "framework/render/frame_renderer.h"

namespace lp {

namespace {

// Uniform noise; with `grey`, every channel of a pixel holds the same value.
Image noise_frame(int w, int h, int c, bool grey = false) {
  Image img(w, h, c);
  Stream rng(1, 0, 0, Purpose::Test);
  for (std::size_t i = 0; i < img.data.size(); ++i)
    img.data[i] = grey && i % static_cast<std::size_t>(c) != 0 ? img.data[i - 1] : static_cast<float>(rng.uniform());
  return img;
}

// The cores are shared: with --benchmark_repetitions, the fastest repetition is the best guess
// at the unloaded figure.
double fastest(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

tbb::global_control threads(const benchmark::State& state, int arg) {
  return tbb::global_control(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(state.range(arg)));
}

}  // namespace

static void BM_BlurDisk1080p(benchmark::State& state) {
  auto limit = threads(state, 1);
  const int channels = static_cast<int>(state.range(0));
  const Image src = noise_frame(1920, 1080, channels, state.range(2) != 0);
  SoftShadowBlur blur(1920, 1080, channels, disk_kernel(25.0));
  Image frame = src;
  for (auto _ : state) {
    // Blurring a blurred frame costs the same; copying back each time would only add noise.
    blur.apply(frame);
    benchmark::DoNotOptimize(frame.data.data());
  }
  state.counters["padded_w"] = blur.padded_width();
  state.counters["padded_h"] = blur.padded_height();
}
// Args: channels, threads, grey (equal channels). 4 channels: layer compositing (RGBA).
BENCHMARK(BM_BlurDisk1080p)
    ->Args({1, 1, 0})
    ->Args({1, 2, 0})
    ->Args({3, 1, 0})
    ->Args({3, 2, 0})
    ->Args({3, 2, 1})
    ->Args({4, 2, 0})
    ->ComputeStatistics("min", fastest)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// Slow: a few iterations only. Also reports the FFT blur's largest deviation from it.
static void BM_DirectConvolution1080p(benchmark::State& state) {
  auto limit = threads(state, 1);
  const int channels = static_cast<int>(state.range(0));
  const Image src = noise_frame(1920, 1080, channels);
  const Image kernel = disk_kernel(25.0);
  Image direct;
  for (auto _ : state) {
    direct = convolve_direct(src, kernel);
    benchmark::DoNotOptimize(direct.data.data());
  }
  Image fft = src;
  SoftShadowBlur blur(1920, 1080, channels, kernel);
  blur.apply(fft);
  double m = 0.0;
  for (std::size_t i = 0; i < fft.data.size(); ++i)
    m = std::max(m, static_cast<double>(std::fabs(fft.data[i] - direct.data[i])));
  state.counters["max_abs_diff_vs_fft"] = m;
}
BENCHMARK(BM_DirectConvolution1080p)
    ->Args({1, 2})
    ->Iterations(2)
    ->ComputeStatistics("min", fastest)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// An animation frame with blur on: render 500 instances, then blur the 3-channel frame. Args:
// threads, grey (1: one foreground colour on a grey background, the paper's light mask, whose
// equal channels are blurred once; 0: every instance in its own colour, three channels blurred).
static void BM_FrameWithBlur1080p500(benchmark::State& state) {
  auto limit = threads(state, 0);
  const auto w = bench::frames(1920, 1080, 500, 60.0);
  FrameRenderer renderer;
  FrameStyle style;
  if (state.range(1) != 0) {
    style.use_instance_colors = false;
    style.background = {1.0f, 1.0f, 1.0f};
    style.foreground = {0.0f, 0.0f, 0.0f};
  }
  SoftShadowBlur blur(1920, 1080, 3, disk_kernel(25.0));
  Image out;
  for (auto _ : state) {
    renderer.render(w.pattern, w.shapes, style, out);
    blur.apply(out);
    benchmark::DoNotOptimize(out.data.data());
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_FrameWithBlur1080p500)
    ->Args({1, 0})
    ->Args({2, 0})
    ->Args({1, 1})
    ->Args({2, 1})
    ->ComputeStatistics("min", fastest)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace lp
