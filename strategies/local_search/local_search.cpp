// local_search: one-instance moves scored incrementally, many per iteration.
//
// {"type": "local_search", ...} in the config's "strategy" block. Its options, their defaults, ranges and
// meanings: `lightplan options strategy/local_search` (docs/options.md), from the describe() in local_search.h.
//
// Candidate k of iteration i draws every number from Stream(seed, i, k, Purpose::Propose).
#include "strategies/local_search/local_search.h"

#include <algorithm>
#include <cmath>

#include "framework/objective/residual_tiles.h"
#include "strategies/common/moves.h"
#include "framework/core/option_reader.h"
#include "strategies/common/options.h"
#include "strategies/local_search/guide_start.h"

namespace lp {

LocalSearch::Options LocalSearch::Options::from_json(const Json& block, const std::string& source,
                                                     const std::string& pointer) {
  auto o = read_options<Options>(block, source, pointer, {"type"});
  o.validate(source, pointer);
  return o;
}

void LocalSearch::Options::validate(const std::string& source, const std::string& pointer) const {
  auto bad = [&](const char* key, double v, const std::string& what) { fail_option(source, pointer, key, v, what); };
  double total = 0.0;
  for (double w : moves.w) total += w;
  if (!(total > 0.0))
    fail_input(source,
               pointer_join(pointer, "moves") + ": the move weights are all 0 (give at least one a positive weight)");
  if (max_instances > 0 && initial_count > max_instances)
    bad("initial_count", initial_count, "must be <= max_instances (" + std::to_string(max_instances) + ")");
  if (scale_min > 0 && scale_max > 0 && !(scale_max >= scale_min))
    bad("scale_max", scale_max, "must be >= scale_min (" + quote_number(scale_min) + ")");
}

namespace {

// Where the objective blurs it has no z_LB; runs scored pixel for pixel keep the fixed mix, no
// split, no guide start and the finer scales, so their bits stay as they were.
bool blurs(const Objective& objective) { return !std::isfinite(objective.lower_bound()); }

}  // namespace

std::array<double, 2> LocalSearch::Options::scale_range(const Objective& objective) const {
  const bool pixel_for_pixel = !blurs(objective);
  const double lo = pixel_for_pixel ? 1.5 : 3.0, hi = pixel_for_pixel ? 20.0 : 40.0;
  // One side set: the other side's default, moved so that the range is not empty.
  const double min = scale_min > 0 ? scale_min : scale_max > 0 ? std::min(lo, scale_max) : lo;
  return {min, scale_max > 0 ? scale_max : std::max(hi, min)};
}

int LocalSearch::Options::instance_cap(int width, int height) const {
  if (max_instances > 0) return max_instances;
  const std::int64_t by_area = std::int64_t{width} * height / 16;
  return static_cast<int>(std::clamp<std::int64_t>(by_area, 5000, 1'000'000));
}

namespace {

MoveMix::Settings mix_settings(const LocalSearch::Options& o, const Objective& objective) {
  MoveMix::Settings s;
  s.adaptive = o.mix == LocalSearch::Options::Mix::Adaptive && blurs(objective);
  return s;
}

}  // namespace

std::vector<std::string> LocalSearch::columns() const {
  if (options_.annealed()) return {"temperature"};
  return {};
}

LocalMoveProposer::LocalMoveProposer(const LocalSearch::Options& options, const Objective& objective, int shape_count,
                                     std::uint64_t seed)
    : o_(options), objective_(objective), shape_count_(std::max(1, shape_count)),
      cap_(options.instance_cap(objective.width(), objective.height())), scales_(options.scale_range(objective)),
      seed_(seed), mix_(options.weights(), mix_settings(options, objective)),
      split_(blurs(objective) ? options.split : 0.0) {}

void LocalMoveProposer::begin_iteration(const Pattern&, std::int64_t iteration, int candidates) {
  drawn_at_ = iteration;
  drawn_.assign(static_cast<std::size_t>(std::max(0, candidates)), -1);
}

void LocalMoveProposer::observe(std::int64_t iteration, std::span<const double> z, double z_reference) {
  const bool drawn = iteration == drawn_at_;
  for (int k = 0; k < static_cast<int>(z.size()); ++k) {
    const auto at = static_cast<std::size_t>(k);
    const int kind =
        drawn && at < drawn_.size() && drawn_[at] >= 0 ? drawn_[at] : static_cast<int>(kind_of(iteration, k));
    mix_.record(kind, std::max(0.0, z_reference - z[at]));
  }
  mix_.end_iteration(iteration);
}

void LocalMoveProposer::prepare(const Pattern&, double, const ReferenceState* state) {
  tiles_ = state ? objective_.residual_tiles(*state) : nullptr;
  add_cdf_.clear();
  if (!tiles_) return;
  double run = 0.0;
  add_cdf_.reserve(tiles_->sum.size());
  for (int t = 0; t < static_cast<int>(tiles_->sum.size()); ++t) {
    const double g = tiles_->mean(t);
    if (g > o_.lambda_cre) run += (g - o_.lambda_cre) / (1.0 - o_.lambda_cre);
    add_cdf_.push_back(run);
  }
  if (!(run > 0.0)) add_cdf_.clear();
}

MoveKind LocalMoveProposer::draw_kind(Stream& rng) const {
  const auto& cdf = mix_.cdf();
  const double u = rng.uniform() * cdf.back();
  int kind = 0;
  while (kind + 1 < kMoveKinds && !(u < cdf[static_cast<std::size_t>(kind)])) ++kind;
  return static_cast<MoveKind>(kind);
}

MoveKind LocalMoveProposer::kind_of(std::int64_t iteration, int k) const {
  Stream rng(seed_, static_cast<std::uint64_t>(iteration), static_cast<std::uint64_t>(k), Purpose::Propose);
  return draw_kind(rng);
}

Instance LocalMoveProposer::new_instance(Stream& rng, double x0, double y0, double x1, double y1) const {
  Instance in;
  in.x = rng.uniform(x0, x1);
  in.y = rng.uniform(y0, y1);
  in.scale = scales_[0] * std::pow(scales_[1] / scales_[0], rng.uniform());
  in.rotation = {rng.uniform(-o_.tilt_max, o_.tilt_max), rng.uniform(-o_.tilt_max, o_.tilt_max),
                 rng.uniform(-180.0, 180.0)};
  in.shape = static_cast<int>(rng.below(static_cast<std::uint32_t>(shape_count_)));
  return in;
}

void LocalMoveProposer::propose(const Pattern& reference, std::int64_t iteration, int k, ChangeSet& out) const {
  Stream rng(seed_, static_cast<std::uint64_t>(iteration), static_cast<std::uint64_t>(k), Purpose::Propose);
  MoveKind m = draw_kind(rng);  // kind_of()'s draw
  if (iteration == drawn_at_ && static_cast<std::size_t>(k) < drawn_.size())
    drawn_[static_cast<std::size_t>(k)] = static_cast<std::int8_t>(m);
  const std::size_t n = reference.instances.size();
  const double w = reference.width, h = reference.height;
  if (n == 0) m = MoveKind::Add;
  if (m == MoveKind::Add) {
    if (n >= static_cast<std::size_t>(cap_)) return;  // an empty change: scores as the reference
    if (add_cdf_.empty()) {
      out.added.push_back(new_instance(rng, 0.0, 0.0, w, h));
      return;
    }
    const double pick = rng.uniform() * add_cdf_.back();
    const int t = static_cast<int>(std::upper_bound(add_cdf_.begin(), add_cdf_.end(), pick) - add_cdf_.begin());
    int x0, y0, x1, y1;
    tiles_->bounds(std::min(t, static_cast<int>(add_cdf_.size()) - 1), x0, y0, x1, y1);
    out.added.push_back(new_instance(rng, x0, y0, x1, y1));
    return;
  }
  const auto i = static_cast<std::int32_t>(rng.below(static_cast<std::uint32_t>(n)));
  if (m == MoveKind::Delete) {
    out.removed.push_back(i);
    return;
  }
  Instance in = reference.instances[static_cast<std::size_t>(i)];
  switch (m) {
    case MoveKind::Move: {
      const double step = o_.move_sigma * in.scale;
      in.x = std::clamp(in.x + step * rng.normal(), 0.0, w);
      in.y = std::clamp(in.y + step * rng.normal(), 0.0, h);
      break;
    }
    case MoveKind::Rotate:
      in.rotation[2] = wrap_degrees(in.rotation[2] + o_.rotation_sigma * rng.normal());
      break;
    case MoveKind::Tilt:
      in.rotation[0] = std::clamp(in.rotation[0] + o_.tilt_sigma * rng.normal(), -o_.tilt_max, o_.tilt_max);
      in.rotation[1] = std::clamp(in.rotation[1] + o_.tilt_sigma * rng.normal(), -o_.tilt_max, o_.tilt_max);
      break;
    case MoveKind::Scale:
      if (split_ > 0.0 && n < static_cast<std::size_t>(cap_) && rng.uniform() < split_ &&
          split_in_two(rng, in, w, h, out))
        break;
      in.scale = std::clamp(in.scale * std::exp(o_.scale_sigma * rng.normal()), scales_[0], scales_[1]);
      break;
    case MoveKind::Shape:
      if (shape_count_ > 1) {
        const int other = static_cast<int>(rng.below(static_cast<std::uint32_t>(shape_count_ - 1)));
        in.shape = other >= in.shape ? other + 1 : other;
      }
      break;
    default:
      break;
  }
  if (in != reference.instances[static_cast<std::size_t>(i)]) out.replaced.emplace_back(i, in);
}

bool LocalMoveProposer::split_in_two(Stream& rng, Instance& in, double w, double h, ChangeSet& out) const {
  // Two of half the area each, their centres 0.7 x scale apart on a random axis: about the same
  // light where it was, in a finer grain, which one-instance moves reach only through an add and a
  // rescale that each make z worse alone (RESULTS.md, 2026-12-24 night).
  const double half = in.scale / std::sqrt(2.0);
  if (half < scales_[0]) return false;
  const double a = rng.uniform(0.0, 6.283185307179586), dx = 0.35 * in.scale * std::cos(a),
               dy = 0.35 * in.scale * std::sin(a);
  Instance other = in;
  other.scale = in.scale = half;
  other.x = std::clamp(in.x - dx, 0.0, w);
  other.y = std::clamp(in.y - dy, 0.0, h);
  other.rotation[2] = rng.uniform(-180.0, 180.0);
  in.x = std::clamp(in.x + dx, 0.0, w);
  in.y = std::clamp(in.y + dy, 0.0, h);
  out.added.push_back(other);
  return true;
}

GuideStartSettings LocalSearch::guide_start_settings(const LocalMoveProposer& moves) const {
  // Cells of the smallest instance's area: the finest grain a start can have, which a sigma-3 blur
  // smooths best; the relaxation then sizes each instance within the moves' range. Relaxed from
  // cells of 1.5 x scale_min, the former start's, z / z_ht at 10,000 iterations was 3-55% higher
  // (the ramp level). Up to 0.8 of the cap (was half): where the cap bounds the start (ramp,
  // foliage), 13-18% lower z at 30,000 iterations; the whole cap, which leaves no room to add, was
  // better on the ramp and 2-3% worse on foliage (benchmarks/RESULTS.md).
  GuideStartSettings s{moves.scales()[0], static_cast<int>(moves.instance_cap() * 4LL / 5), {}};
  s.relax.scale_min = moves.scales()[0];
  s.relax.scale_max = moves.scales()[1];
  return s;
}

RunSummary LocalSearch::run(const Problem& problem, Pattern& inout, const Budget& budget, const Observers& observers) {
  const int shape_count = static_cast<int>(problem.shapes.size());
  LocalMoveProposer moves(options_, problem.objective, shape_count, problem.seed);
  if (inout.instances.empty() && options_.initial_count > 0)
    inout = random_start(inout, options_.initial_count, {moves.scales()[0], moves.scales()[1], options_.tilt_max},
                         shape_count, problem.seed);
  else if (inout.instances.empty() && options_.start == Options::Start::Guide && blurs(problem.objective))
    inout = guide_start(inout, problem.guide, problem.shapes, guide_start_settings(moves), problem.seed);
  LoopSettings settings{name(), options_.candidates, problem.seed};
  settings.accept_disjoint = options_.accept_disjoint;
  settings.max_instances = moves.instance_cap();
  settings.screen = options_.screen && !options_.annealed();
  if (!options_.annealed()) return run_stochastic_loop(problem.objective, moves, settings, inout, budget, observers);
  AnnealingProposer annealing(moves, options_.schedule, problem.seed);
  settings.columns = 1;
  return run_stochastic_loop(problem.objective, annealing, settings, inout, budget, observers);
}

}  // namespace lp
