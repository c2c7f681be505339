#include "tests/support/random_pattern.h"

#include "framework/core/rng.h"
#include "framework/render/shape_loader.h"

namespace lp::test {

Image random_guide(int w, int h, std::uint64_t seed) {
  Image g(w, h, 1);
  Stream rng(seed, 0, 0, Purpose::Test);
  for (auto& v : g.data) v = static_cast<float>(rng.uniform());
  return g;
}

Image half_grey_half_binary(int w, int h, int split, std::uint64_t seed) {
  Image g = random_guide(w, h, seed);
  for (int y = 0; y < h; ++y)
    for (int x = split; x < w; ++x) g.data[static_cast<std::size_t>(y) * w + x] = ((x / 6 + y / 6) % 2) ? 1.0f : 0.0f;
  return g;
}

Pattern random_pattern(int width, int height, int count, double scale_lo, double scale_hi, std::uint64_t seed,
                       bool flat) {
  Pattern p;
  p.width = width;
  p.height = height;
  p.shapes = {"builtin:triangle", "builtin:square", "builtin:circle", "builtin:leaf"};
  Stream rng(seed, 0, 0, Purpose::Test);
  for (int i = 0; i < count; ++i) {
    Instance in;
    in.x = rng.uniform(-0.05 * width, 1.05 * width);
    in.y = rng.uniform(-0.05 * height, 1.05 * height);
    in.scale = rng.uniform(scale_lo, scale_hi);
    in.rotation = {flat ? 0.0 : rng.uniform(-60, 60), flat ? 0.0 : rng.uniform(-60, 60), rng.uniform(-180, 180)};
    in.shape = static_cast<int>(rng.below(4));
    in.color = {static_cast<float>(rng.uniform()), static_cast<float>(rng.uniform()),
                static_cast<float>(rng.uniform())};
    p.instances.push_back(in);
  }
  return p;
}

ShapeSet builtin_shapes() {
  return load_shapes({"builtin:triangle", "builtin:square", "builtin:circle", "builtin:leaf"});
}

}  // namespace lp::test
