#include "benchmarks/workloads.h"

#include <cmath>

#include "framework/core/rng.h"
#include "framework/render/raster.h"
#include "framework/render/shape_loader.h"

namespace lp::bench {

Image blob_guide(int width, int height, std::uint64_t seed) {
  Image g(width, height, 1);
  Stream rng(seed, 0, 0, Purpose::Test);
  struct Blob {
    double x, y, r;
  };
  std::vector<Blob> blobs;
  for (int i = 0; i < 6; ++i)
    blobs.push_back({rng.uniform(0, width), rng.uniform(0, height), rng.uniform(0.08, 0.2) * width});
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) {
      double v = 0;
      for (const auto& b : blobs) v += std::exp(-((x - b.x) * (x - b.x) + (y - b.y) * (y - b.y)) / (2 * b.r * b.r));
      g.at(x, y) = static_cast<float>(std::min(1.0, v));
    }
  return g;
}

static Pattern scatter(int width, int height, int count, double scale, int shapes, std::uint64_t seed) {
  Pattern p;
  p.width = width;
  p.height = height;
  p.shapes = {"builtin:triangle", "builtin:square", "builtin:circle", "builtin:leaf"};
  p.shapes.resize(shapes);
  Stream rng(seed, 1, 0, Purpose::Test);
  for (int i = 0; i < count; ++i) {
    Instance in;
    in.x = rng.uniform(0, width);
    in.y = rng.uniform(0, height);
    in.scale = scale * rng.uniform(0.85, 1.15);
    in.rotation = {rng.uniform(-30, 30), rng.uniform(-30, 30), rng.uniform(-180, 180)};
    in.shape = static_cast<int>(rng.below(static_cast<std::uint32_t>(shapes)));
    in.color = {static_cast<float>(rng.uniform()), static_cast<float>(rng.uniform()),
                static_cast<float>(rng.uniform())};
    p.instances.push_back(in);
  }
  return p;
}

Workload w1() {
  Workload w;
  w.guide = blob_guide(512, 512, 1);
  w.pattern = scatter(512, 512, 300, 32.0, 3, 2);
  w.shapes = load_shapes(w.pattern.shapes);
  return w;
}

std::vector<ChangeSet> w1_moves(const Workload& w, double& touched_pixels) {
  std::vector<ChangeSet> moves(1024);
  Stream rng(11, 0, 0, Purpose::Test);
  RasterScratch rs;
  double px = 0;
  auto pixels = [&](const Instance& in) {
    rasterize_instance(*w.shapes[in.shape], in, w.pattern.width, w.pattern.height, rs,
                       [&](int, int x0, int x1) { px += x1 - x0; });
  };
  for (auto& m : moves) {
    const auto i = static_cast<std::int32_t>(rng.below(static_cast<std::uint32_t>(w.pattern.instances.size())));
    Instance in = w.pattern.instances[static_cast<std::size_t>(i)];
    pixels(in);
    in.x += rng.normal(0, 2);
    in.y += rng.normal(0, 2);
    in.rotation[2] += rng.normal(0, 10);
    pixels(in);
    m.replaced.emplace_back(i, in);
  }
  touched_pixels = px / static_cast<double>(moves.size());
  return moves;
}

Workload frames(int width, int height, int count, double scale) {
  Workload w;
  w.pattern = scatter(width, height, count, scale, 4, 3);
  w.shapes = load_shapes(w.pattern.shapes);
  return w;
}

}  // namespace lp::bench
