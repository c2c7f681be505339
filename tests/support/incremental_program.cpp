#include "tests/support/incremental_program.h"

#include <algorithm>

#include <memory>

#include "framework/animate/guide_groups.h"
#include "framework/animate/in_motion_objective.h"
#include "framework/objective/density.h"
#include "framework/objective/density_state.h"
#include "framework/objective/mean_abs_difference.h"
#include "framework/objective/mean_abs_state.h"
#include "tests/support/test_shapes.h"

namespace lp::test {

namespace {

// Reads the input a byte or a few at a time; past the end it reads zeros.
struct Reader {
  const std::uint8_t* p;
  std::size_t n;
  std::uint8_t byte() { return n ? (--n, *p++) : 0; }
  double unit() { return (byte() * 256 + byte()) / 65535.0; }
  bool done() const { return n == 0; }
};

lp::Instance instance(Reader& r, int w, int h, int shapes) {
  lp::Instance in;
  in.x = -0.25 * w + 1.5 * w * r.unit();
  in.y = -0.25 * h + 1.5 * h * r.unit();
  const std::uint8_t s = r.byte();
  in.scale = s < 250 ? 0.25 + s * 0.2 : 50.0 + (s - 250) * 200.0;  // mostly small, a few huge
  in.rotation = {-90 + 180 * r.unit(), -90 + 180 * r.unit(), -180 + 360 * r.unit()};
  in.shape = r.byte() % shapes;
  return in;
}

}  // namespace

std::string run_incremental_program(const std::uint8_t* data, std::size_t size) {
  static const lp::ShapeSet shapes = every_fill_path_shapes();
  const int ns = static_cast<int>(shapes.size());
  Reader r{data, size};
  const int w = 1 + r.byte() % 48, h = 1 + r.byte() % 48;
  lp::Image guide(w, h, 1);
  const std::uint8_t g0 = r.byte(), g1 = r.byte();
  for (std::size_t i = 0; i < guide.data.size(); ++i)
    guide.data[i] = static_cast<float>(((i * (g0 | 1) + g1 * 7) % 257) / 256.0);
  // The guide's second byte's high bit picks density, its first byte the sigma (0.5 to 8.25).
  const bool density = g1 & 0x80;
  std::unique_ptr<lp::Objective> made;
  if (density) made = std::make_unique<lp::DensityObjective>(guide, shapes, 0.5 + (g0 % 32) * 0.25);
  else made = std::make_unique<lp::MeanAbsDifference>(guide, shapes);
  // Bit 6 of the first byte wraps it in in_motion: 2 frames of a lively 12-frame loop, the
  // instances with ids (bit 5 of the second: without, whose changes are scored whole), the
  // pattern at rest weighted 0.25 when bit 4 of the second is set, and with bit 3 a price on
  // stillness (the visible-motion term), a hinge at a floor of 0.05 or, with bit 2, linear.
  const bool moving = g0 & 0x40;
  if (moving) {
    lp::AnimationOptions o;
    o.groups = 2;
    o.signal_pool = 4;
    o.group.major = 0.3 * w;
    o.group.range = 0.5 * w;
    const auto groups = lp::guide_groups(guide, o);
    made = std::make_unique<lp::InMotionObjective>(
        std::move(made), groups, o, 12, lp::in_motion_times(2, 12, lp::InMotionObjective::Sampling::Stratified, 3),
        (g1 & 0x10) ? 0.25 : 0.0,
        (g1 & 0x08) ? std::make_shared<lp::VisibleMotionTerm>(shapes, w, h, 3.0, (g1 & 0x04) ? 1.0 : 0.05) : nullptr);
  }
  const lp::Objective& obj = *made;
  lp::Pattern ref;
  ref.width = w;
  ref.height = h;
  ref.has_ids = !(g1 & 0x20);
  for (int i = 0, n = r.byte() % 16; i < n; ++i) {
    ref.instances.push_back(instance(r, w, h, ns));
    if (ref.has_ids) ref.instances.back().id = static_cast<std::uint64_t>(i) * 3;
  }
  const auto scratch = obj.make_scratch();
  auto state = obj.make_reference(ref, *scratch);
  if (state->z != obj.evaluate(ref, *scratch)) return "the reference state's z differs";
  for (int step = 0; step < 24 && !r.done(); ++step) {
    lp::ChangeSet c;
    const auto n = static_cast<std::int32_t>(ref.instances.size());
    const std::uint8_t op = r.byte();
    std::uint8_t b = 0;
    for (std::int32_t i = 0; i < n; ++i) {  // each instance: kept, replaced or removed, by a bit pair
      if (i % 4 == 0) b = (op & 1) ? r.byte() : 0;
      const int what = (op & 1) ? (b >> (2 * (i % 4))) & 3 : 0;
      if (what == 1) c.replaced.emplace_back(i, instance(r, w, h, ns));
      else if (what == 2) c.removed.push_back(i);
    }
    if (op & 2 && n > 0) {  // remove the last one
      if (c.removed.empty() || c.removed.back() != n - 1) {
        if (!c.replaced.empty() && c.replaced.back().first == n - 1) c.replaced.pop_back();
        c.removed.push_back(n - 1);
      }
    }
    for (int a = 0, na = (op >> 2) % 4; a < na; ++a) c.added.push_back(instance(r, w, h, ns));
    lp::Pattern changed;
    lp::apply_change(ref, c, changed);
    const double full = obj.evaluate(changed, *scratch);
    if (obj.evaluate_change(*state, ref, c, *scratch) != full) return "a change's z differs";
    if (op & 16) {
      obj.apply_change(*state, ref, c, *scratch);
      ref = std::move(changed);
      if (state->z != full) return "the moved state's z differs";
    }
  }
  const auto fresh = obj.make_reference(ref, *scratch);
  if (moving) return fresh->z == state->z ? "" : "the moved state's z differs";
  if (density) {
    const auto& a = static_cast<const lp::DensityState&>(*state);
    const auto& b = static_cast<const lp::DensityState&>(*fresh);
    if (a.count != b.count || a.blurred != b.blurred || a.sum != b.sum || a.tiles.sum != b.tiles.sum)
      return "the moved state differs";
    return "";
  }
  const auto& a = static_cast<const lp::MeanAbsState&>(*state);
  const auto& b = static_cast<const lp::MeanAbsState&>(*fresh);
  if (a.count != b.count || a.numerator != b.numerator || a.tiles.sum != b.tiles.sum) return "the moved state differs";
  return "";
}

}  // namespace lp::test
