#include "tests/support/random_change.h"

#include <set>

namespace lp::test {

Instance random_instance(Stream& rng, int w, int h, int shapes) {
  Instance in;
  in.x = rng.uniform(-0.2 * w, 1.2 * w);
  in.y = rng.uniform(-0.2 * h, 1.2 * h);
  in.scale = rng.uniform() < 0.1 ? rng.uniform(40, 160) : rng.uniform(0.5, 30);
  const bool flat = rng.uniform() < 0.3;
  in.rotation = {flat ? 0.0 : rng.uniform(-80, 80), flat ? 0.0 : rng.uniform(-80, 80), rng.uniform(-180, 180)};
  in.shape = static_cast<int>(rng.below(static_cast<std::uint32_t>(shapes)));
  return in;
}

Pattern random_pattern_with_ids(Stream& rng, int w, int h, int shapes) {
  Pattern p;
  p.width = w;
  p.height = h;
  p.has_ids = true;
  for (int i = 0, n = static_cast<int>(rng.below(14)); i < n; ++i) {
    p.instances.push_back(random_instance(rng, w, h, shapes));
    p.instances.back().id = static_cast<std::uint64_t>(i) * 5;
  }
  return p;
}

ChangeSet random_change(Stream& rng, const Pattern& p, int shapes) {
  ChangeSet c;
  const auto n = static_cast<std::int32_t>(p.instances.size());
  std::set<std::int32_t> touched;
  const int mode = static_cast<int>(rng.below(10));
  if (mode == 0 && n > 0) {  // remove everything
    for (std::int32_t i = 0; i < n; ++i) c.removed.push_back(i);
    return c;
  }
  if (mode == 1 && n > 0) {  // remove the last one
    c.removed.push_back(n - 1);
    return c;
  }
  const int replace = n > 0 ? static_cast<int>(rng.below(4)) : 0, remove = n > 0 ? static_cast<int>(rng.below(3)) : 0;
  std::set<std::int32_t> rep, rem;
  for (int k = 0; k < replace; ++k) rep.insert(static_cast<std::int32_t>(rng.below(static_cast<std::uint32_t>(n))));
  for (int k = 0; k < remove; ++k) {
    const auto i = static_cast<std::int32_t>(rng.below(static_cast<std::uint32_t>(n)));
    if (!rep.count(i)) rem.insert(i);
  }
  for (std::int32_t i : rep) {
    Instance in = p.instances[static_cast<std::size_t>(i)];
    if (rng.uniform() < 0.5) {  // a small move, overlapping its old place
      in.x += rng.normal(0, 3);
      in.y += rng.normal(0, 3);
      in.rotation[2] += rng.normal(0, 10);
    } else {
      in = random_instance(rng, p.width, p.height, shapes);
    }
    c.replaced.emplace_back(i, in);
  }
  c.removed.assign(rem.begin(), rem.end());
  const int add = static_cast<int>(rng.below(4));
  for (int k = 0; k < add; ++k) c.added.push_back(random_instance(rng, p.width, p.height, shapes));
  return c;
}

}  // namespace lp::test
