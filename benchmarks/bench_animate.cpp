// Speed of animation (issue #5): 1920x1080, 500 instances, antialiased and coloured.
//   BM_AnimatePoseRender/T    motion step + frame render at T threads (target >= 60 fps at 2)
//   BM_AnimateMP4/T/preset    the whole pipeline into an H.264 MP4 via ffmpeg (target >= 25 fps
//                             at 2); preset 0 = ultrafast, 1 = superfast, 2 = veryfast
//   BM_LayeredMasks/T         issue #6's scene: two mask layers of 250 instances each (the 500
//                             split in two), each blurred by its own disk (radius 25 and 10 px),
//                             composited: pose + render + blur + composite, no files
// Environment: LIGHTPLAN_BENCH_SAVE_PATTERN=path.json saves the workload as a pattern file, for
// the end-to-end and memory measurements through the CLI (see benchmarks/RESULTS.md).
#include <benchmark/benchmark.h>

#include <sys/resource.h>

#include <cstdlib>
#include <filesystem>

#include <tbb/global_control.h>

#include "benchmarks/workloads.h"
#include "framework/animate/animator.h"
#include "framework/animate/motion.h"
#include "framework/pattern/pattern_io.h"
#include "framework/post/blur.h"
#include "framework/render/frame_renderer.h"

namespace lp {

namespace {
const bench::Workload& workload() {
  static const bench::Workload w = [] {
    auto w = bench::frames(1920, 1080, 500, 60.0);
    if (const char* save = std::getenv("LIGHTPLAN_BENCH_SAVE_PATTERN")) save_pattern(save, w.pattern);
    return w;
  }();
  return w;
}
const char* kPresets[] = {"ultrafast", "superfast", "veryfast"};

// CPU seconds of this process and of its reaped children (ffmpeg). On a shared machine the wall
// clock measures the neighbours too; frames per CPU-second, divided over the 2 cores the target
// names, estimates the unloaded rate (an upper bound: it assumes perfect overlap).
double cpu_seconds(int who) {
  rusage u{};
  getrusage(who, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}
}  // namespace

static void BM_AnimatePoseRender(benchmark::State& state) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(state.range(0)));
  const auto& w = workload();
  Motion motion(w.pattern, AnimationOptions{}, 300);  // a 10 s loop; iterations past it go round again
  FrameRenderer renderer;
  FrameStyle style;
  Pattern pose;
  Image out;
  const double cpu0 = cpu_seconds(RUSAGE_SELF);
  for (auto _ : state) {
    motion.next(pose);
    renderer.render(pose, w.shapes, style, out);
    benchmark::DoNotOptimize(out.data.data());
  }
  const double cpu = cpu_seconds(RUSAGE_SELF) - cpu0;
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["cpu_ms_per_frame"] = 1e3 * cpu / static_cast<double>(state.iterations());
  state.counters["fps_est_unloaded"] =
      static_cast<double>(std::min<std::int64_t>(state.range(0), 2)) * static_cast<double>(state.iterations()) / cpu;
}
BENCHMARK(BM_AnimatePoseRender)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();

static void BM_LayeredMasks(benchmark::State& state) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(state.range(0)));
  const auto& w = workload();
  Pattern far = w.pattern, near = w.pattern;
  far.instances.resize(w.pattern.instances.size() / 2);
  near.instances.erase(near.instances.begin(), near.instances.begin() + static_cast<long>(far.instances.size()));
  FrameStyle mask;
  mask.background = {1.0f, 1.0f, 1.0f};
  mask.use_instance_colors = false;
  mask.foreground = {0.0f, 0.0f, 0.0f};
  AnimationOptions near_motion;
  near_motion.seed = 2;
  AnimationJob job;
  job.layers = {{&far, &w.shapes, AnimationOptions{}, mask}, {&near, &w.shapes, near_motion, mask}};
  SoftShadowBlur far_blur(far.width, far.height, layer_blur_channels(job.layers[0], 0), disk_kernel(25.0));
  SoftShadowBlur near_blur(far.width, far.height, layer_blur_channels(job.layers[1], 1), disk_kernel(10.0));
  job.layers[0].blur = &far_blur;
  job.layers[1].blur = &near_blur;
  job.frames = 150;  // as a 5 s clip: the motion's set-up (excitations) is paid once per clip
  const double cpu0 = cpu_seconds(RUSAGE_SELF);
  for (auto _ : state) run_animation(job);
  const double cpu = cpu_seconds(RUSAGE_SELF) - cpu0;
  const double n = static_cast<double>(state.iterations() * job.frames);
  state.counters["fps"] = benchmark::Counter(n, benchmark::Counter::kIsRate);
  state.counters["cpu_ms_per_frame"] = 1e3 * cpu / n;
  state.counters["fps_est_unloaded"] = static_cast<double>(std::min<std::int64_t>(state.range(0), 2)) * n / cpu;
}
BENCHMARK(BM_LayeredMasks)->Arg(1)->Arg(2)->Unit(benchmark::kSecond)->UseRealTime();

static void BM_AnimateMP4(benchmark::State& state) {
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, static_cast<std::size_t>(state.range(0)));
  const auto& w = workload();
  const long long frames = 150;
  const auto target = std::filesystem::temp_directory_path() / "lightplan-bench-animate.mp4";
  const double cpu0 = cpu_seconds(RUSAGE_SELF) + cpu_seconds(RUSAGE_CHILDREN);
  for (auto _ : state) {
    VideoSettings vs;
    vs.width = w.pattern.width;
    vs.height = w.pattern.height;
    vs.preset = kPresets[state.range(1)];
    VideoWriter video(target, vs);
    AnimationJob job;
    job.layers.emplace_back(&w.pattern, &w.shapes);
    job.frames = frames;
    job.video = &video;
    run_animation(job);
    video.finish();
  }
  std::filesystem::remove(target);
  const double cpu = cpu_seconds(RUSAGE_SELF) + cpu_seconds(RUSAGE_CHILDREN) - cpu0;
  const double n = static_cast<double>(state.iterations() * frames);
  state.counters["fps"] = benchmark::Counter(n, benchmark::Counter::kIsRate);
  state.counters["cpu_ms_per_frame"] = 1e3 * cpu / n;  // lightplan and ffmpeg together
  state.counters["fps_est_unloaded"] = 2.0 * n / cpu;
  state.SetLabel(kPresets[state.range(1)]);
}
BENCHMARK(BM_AnimateMP4)
    ->Args({2, 0})
    ->Args({2, 1})
    ->Args({2, 2})
    ->Iterations(1)
    ->Unit(benchmark::kSecond)
    ->UseRealTime();

}  // namespace lp
