// local_search: one-instance moves scored incrementally, many per iteration.
//
// {"type": "local_search", ...} in the config's "strategy" block. Every option, its default and
// its meaning (sizes in render pixels, angles in degrees); `lightplan options
// strategy/local_search` lists them from the Options' describe() in local_search.h, and
// tests/option_docs_test.cpp holds this table to that list:
//
//   candidates        128      K, moves proposed per iteration, each scored from the pixels of
//                              the one or two instances it touches (objective.h)
//   acceptance        "greedy" "greedy": the best move is taken if it lowers z; "annealed": by the
//                              Metropolis rule on `schedule`; the run returns the best pattern seen
//   schedule          {}       the temperature of "annealed" (unused when greedy): simulated_annealing's
//                              schedule block (type, t0, cooling, length, warmup,
//                              initial_acceptance; see there)
//     type            "exponential"
//     t0              (estimated)
//     cooling         0.995
//     length          10000
//     warmup          20
//     initial_acceptance 0.5
//   accept_disjoint   true     after the best, also take every other move that lowers z whose
//                              pixels meet no taken move's and that changes no instance a taken
//                              move changes, in order of z then candidate index (so results do not
//                              depend on the thread count)
//   moves             {}       relative weights of the move kinds (each in [0, 1e6], not all 0):
//     add             3        a new instance, placed in a residual tile of the objective drawn
//                              with the paper's p_cre = (g - lambda_cre) / (1 - lambda_cre) for
//                              tiles with mean R = g > lambda_cre (uniform over the frame if none
//                              is, or the objective keeps no tiles); scale log-uniform in
//                              [scale_min, scale_max], rotation and tilts uniform, shape uniform
//     delete          1        an instance, uniform
//     move            2        its centre by normal(0, move_sigma x scale) per axis
//     rotate          1        its rotation about z by normal(0, rotation_sigma)
//     tilt            0.5      its rotations about x and y by normal(0, tilt_sigma), clamped to
//                              [-tilt_max, tilt_max]
//     scale           2        its scale times exp(normal(0, scale_sigma)), clamped to
//                              [scale_min, scale_max]
//     shape           0.5      another of the shapes, uniform
//                              (moves other than add pick their instance uniformly; with no
//                              instance every move is an add)
//   initial_count     0        instances of the random starting pattern (when starting empty)
//   max_instances     5000     no add beyond this many instances
//   scale_min         3        new instances' scale range, and the clamp of the scale move
//   scale_max         40
//   move_sigma        0.15
//   rotation_sigma    20
//   tilt_sigma        5
//   tilt_max          30       [0, 90); 0 keeps shapes flat (the tilt move then does nothing)
//   scale_sigma       0.2
//   lambda_cre        0.3      in [0, 1)
//
// Candidate k of iteration i draws every number from Stream(seed, i, k, Purpose::Propose).
#include "strategies/local_search/local_search.h"

#include <algorithm>
#include <cmath>

#include "framework/objective/residual_tiles.h"
#include "strategies/common/moves.h"
#include "framework/core/option_reader.h"
#include "strategies/common/options.h"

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
    fail_input(source, pointer_join(pointer, "moves") + ": the move weights are all 0 (give at least one a positive weight)");
  if (initial_count > max_instances)
    bad("initial_count", initial_count, "must be <= max_instances (" + std::to_string(max_instances) + ")");
  if (!(scale_max >= scale_min)) bad("scale_max", scale_max, "must be >= scale_min (" + quote_number(scale_min) + ")");
}

std::vector<std::string> LocalSearch::columns() const {
  if (options_.annealed()) return {"temperature"};
  return {};
}

LocalMoveProposer::LocalMoveProposer(const LocalSearch::Options& options, const Objective& objective, int shape_count,
                                     std::uint64_t seed)
    : o_(options), objective_(objective), shape_count_(std::max(1, shape_count)), seed_(seed) {
  double run = 0.0;
  for (int i = 0; i < kMoveKinds; ++i) kind_cdf_[static_cast<std::size_t>(i)] = run += o_.weights()[static_cast<std::size_t>(i)];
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

MoveKind LocalMoveProposer::kind_of(std::int64_t iteration, int k) const {
  Stream rng(seed_, static_cast<std::uint64_t>(iteration), static_cast<std::uint64_t>(k), Purpose::Propose);
  const double u = rng.uniform() * kind_cdf_.back();
  int kind = 0;
  while (kind + 1 < kMoveKinds && !(u < kind_cdf_[static_cast<std::size_t>(kind)])) ++kind;
  return static_cast<MoveKind>(kind);
}

Instance LocalMoveProposer::new_instance(Stream& rng, double x0, double y0, double x1, double y1) const {
  Instance in;
  in.x = rng.uniform(x0, x1);
  in.y = rng.uniform(y0, y1);
  in.scale = o_.scale_min * std::pow(o_.scale_max / o_.scale_min, rng.uniform());
  in.rotation = {rng.uniform(-o_.tilt_max, o_.tilt_max), rng.uniform(-o_.tilt_max, o_.tilt_max), rng.uniform(-180.0, 180.0)};
  in.shape = static_cast<int>(rng.below(static_cast<std::uint32_t>(shape_count_)));
  return in;
}

void LocalMoveProposer::propose(const Pattern& reference, std::int64_t iteration, int k, ChangeSet& out) const {
  Stream rng(seed_, static_cast<std::uint64_t>(iteration), static_cast<std::uint64_t>(k), Purpose::Propose);
  const double u = rng.uniform() * kind_cdf_.back();  // kind_of()'s draw
  int kind = 0;
  while (kind + 1 < kMoveKinds && !(u < kind_cdf_[static_cast<std::size_t>(kind)])) ++kind;
  const std::size_t n = reference.instances.size();
  const double w = reference.width, h = reference.height;
  MoveKind m = static_cast<MoveKind>(kind);
  if (n == 0) m = MoveKind::Add;
  if (m == MoveKind::Add) {
    if (n >= static_cast<std::size_t>(o_.max_instances)) return;  // an empty change: scores as the reference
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
    case MoveKind::Rotate: in.rotation[2] = wrap_degrees(in.rotation[2] + o_.rotation_sigma * rng.normal()); break;
    case MoveKind::Tilt:
      in.rotation[0] = std::clamp(in.rotation[0] + o_.tilt_sigma * rng.normal(), -o_.tilt_max, o_.tilt_max);
      in.rotation[1] = std::clamp(in.rotation[1] + o_.tilt_sigma * rng.normal(), -o_.tilt_max, o_.tilt_max);
      break;
    case MoveKind::Scale: in.scale = std::clamp(in.scale * std::exp(o_.scale_sigma * rng.normal()), o_.scale_min, o_.scale_max); break;
    case MoveKind::Shape:
      if (shape_count_ > 1) {
        const int other = static_cast<int>(rng.below(static_cast<std::uint32_t>(shape_count_ - 1)));
        in.shape = other >= in.shape ? other + 1 : other;
      }
      break;
    default: break;
  }
  if (in != reference.instances[static_cast<std::size_t>(i)]) out.replaced.emplace_back(i, in);
}

RunSummary LocalSearch::run(const Problem& problem, Pattern& inout, const Budget& budget, const Observers& observers) {
  const int shape_count = static_cast<int>(problem.shapes.size());
  if (inout.instances.empty() && options_.initial_count > 0)
    inout = random_start(inout, options_.initial_count, {options_.scale_min, options_.scale_max, options_.tilt_max},
                         shape_count, problem.seed);
  LocalMoveProposer moves(options_, problem.objective, shape_count, problem.seed);
  LoopSettings settings{name(), options_.candidates, problem.seed};
  settings.accept_disjoint = options_.accept_disjoint;
  settings.max_instances = options_.max_instances;
  if (!options_.annealed()) return run_stochastic_loop(problem.objective, moves, settings, inout, budget, observers);
  AnnealingProposer annealing(moves, options_.schedule, problem.seed);
  settings.columns = 1;
  return run_stochastic_loop(problem.objective, annealing, settings, inout, budget, observers);
}

}  // namespace lp
