// cell_heuristic: the paper's optimizer (Ji et al., Section 4.1).
//
// {"type": "cell_heuristic", ...} in the config's "strategy" block. Every option, its default
// and its meaning (sizes in render pixels, angles in degrees):
//
//   candidates            12     K, candidates per iteration (the paper's Figure 5 uses 12)
//   cell_size             32     side of the evaluation lattice's square cells
//   instance_cell_factor  1.0    an instance cell's side = scale x this
//   lambda_cre            0.3    create where a lattice cell has g > lambda_cre, with
//                                p_cre = (g - lambda_cre) / (1 - lambda_cre)
//   lambda_inc            0.05   grow an instance whose cell has g > lambda_inc
//   lambda_rec           -0.05   shrink an instance whose cell has g < lambda_rec
//   lambda_del           -0.3    delete where an instance cell has g < lambda_del, with
//                                p_del = (g - lambda_del) / (-1 - lambda_del)
//                                (-1 < lambda_del <= lambda_rec <= 0 <= lambda_inc <= lambda_cre < 1)
//   initial_count         20     instances of the random starting pattern
//   max_instances         5000   no creation beyond this many instances
//   scale_min, scale_max  8, 40  range of a new instance's scale, and the clamp for all scales
//   scale_step            0.1    grow/shrink multiplies the scale by 1 +/- scale_step x U[0, 1)
//   offset_sigma          1.0    per-candidate perturbation of every centre (normal, pixels)
//   rotation_sigma        3.0    ... of every rotation about z (normal, degrees)
//   tilt_sigma            1.0    ... of every rotation about x and y (normal, degrees)
//   tilt_max              30     rotations about x and y stay within [-tilt_max, tilt_max];
//                                new instances draw them uniformly there (0: flat shapes)
//   perturb_probability   1.0    chance that an instance is perturbed in a candidate (the
//                                paper perturbs every instance: 1)
//
// Heuristics (R, the cells' g and the probabilities) are computed once per reference and reused
// until a candidate is accepted. Candidate k of iteration i draws every number from
// Stream(seed, i, k, Purpose::Propose), so results never depend on the thread count.
#include "strategies/cell_heuristic/cell_heuristic.h"

#include <algorithm>
#include <cmath>

#include "framework/core/error.h"
#include <stdexcept>

#include "strategies/common/options.h"

namespace lp {

double create_probability(double g, double lambda_cre) {
  return g > lambda_cre ? std::min(1.0, (g - lambda_cre) / (1.0 - lambda_cre)) : 0.0;
}

double delete_probability(double g, double lambda_del) {
  return g < lambda_del ? std::min(1.0, (g - lambda_del) / (-1.0 - lambda_del)) : 0.0;
}

CellHeuristic::Options CellHeuristic::Options::from_json(const Json& block, const std::string& source,
                                                         const std::string& pointer) {
  ObjectReader r(block, source, pointer);
  r.allow({"type"});
  Options o;
  o.candidates = read_int_in(r, "candidates", o.candidates, 1, 4096);
  o.cell_size = read_int_in(r, "cell_size", o.cell_size, 1, 1 << 16);
  o.MoveOptions::read(r);
  for (auto [key, field] : {std::pair{"instance_cell_factor", &o.instance_cell_factor}, {"lambda_cre", &o.lambda_cre},
                            {"lambda_inc", &o.lambda_inc}, {"lambda_rec", &o.lambda_rec}, {"lambda_del", &o.lambda_del}})
    *field = r.number(key, *field);
  r.finish();
  o.validate(source, pointer);
  return o;
}

void CellHeuristic::Options::validate(const std::string& source, const std::string& pointer) const {
  auto bad = [&](const char* key, double v, const std::string& what) { fail_option(source, pointer, key, v, what); };
  auto both = [](const char* a, double va, const char* b, double vb) {
    return std::string(" (") + a + " = " + quote_number(va) + ", " + b + " = " + quote_number(vb) + ")";
  };
  if (!(lambda_del > -1.0 && lambda_del <= lambda_rec))
    bad("lambda_del", lambda_del, "must satisfy -1 < lambda_del <= lambda_rec <= 0 (lambda_rec = " + quote_number(lambda_rec) + ")");
  if (!(lambda_rec <= 0.0))
    bad("lambda_rec", lambda_rec, "must satisfy lambda_del <= lambda_rec <= 0 <= lambda_inc" + both("lambda_del", lambda_del, "lambda_inc", lambda_inc));
  if (!(lambda_inc >= 0.0 && lambda_inc <= lambda_cre))
    bad("lambda_inc", lambda_inc, "must satisfy 0 <= lambda_inc <= lambda_cre < 1 (lambda_cre = " + quote_number(lambda_cre) + ")");
  if (!(lambda_cre < 1.0))
    bad("lambda_cre", lambda_cre, "must satisfy lambda_inc <= lambda_cre < 1 (lambda_inc = " + quote_number(lambda_inc) + ")");
  if (candidates < 1) bad("candidates", candidates, "must be >= 1");
  if (cell_size < 1) bad("cell_size", cell_size, "must be >= 1");
  if (!(instance_cell_factor > 0.0)) bad("instance_cell_factor", instance_cell_factor, "must be > 0");
  MoveOptions::validate(source, pointer);
}

CellHeuristicProposer::CellHeuristicProposer(const CellHeuristic::Options& options, const Objective& objective,
                                             int shape_count, std::uint64_t seed)
    : o_(options), perturbation_(options.perturbation()), objective_(objective), scratch_(objective.make_scratch()),
      shape_count_(shape_count), seed_(seed) {
  if (!objective.has_residual())
    throw std::invalid_argument("the cell heuristics need an objective with a difference image R");
}

void CellHeuristicProposer::prepare(const Pattern& reference, double, const ReferenceState*) {
  objective_.cell_indices(reference, o_.cell_size, o_.instance_cell_factor, *scratch_, cells_);
  p_delete_.resize(cells_.instance.size());
  for (std::size_t i = 0; i < cells_.instance.size(); ++i) p_delete_[i] = delete_probability(cells_.instance[i], o_.lambda_del);
  creatable_.clear();
  for (int r = 0; r < cells_.rows; ++r)
    for (int q = 0; q < cells_.columns; ++q) {
      const double p = create_probability(cells_.lattice[static_cast<std::size_t>(r) * cells_.columns + q], o_.lambda_cre);
      if (p <= 0.0) continue;
      int x0, y0, x1, y1;
      cells_.lattice_cell(q, r, reference.width, reference.height, x0, y0, x1, y1);
      creatable_.push_back({double(x0), double(y0), double(x1), double(y1), p});
    }
}

Instance CellHeuristicProposer::random_instance(Stream& rng, double x0, double y0, double x1, double y1) const {
  return lp::random_instance(rng, o_.range(), shape_count_, x0, y0, x1, y1);
}

void CellHeuristicProposer::propose(const Pattern& reference, std::int64_t iteration, int k, ChangeSet& out) const {
  Stream rng(seed_, static_cast<std::uint64_t>(iteration), static_cast<std::uint64_t>(k), Purpose::Propose);
  const double w = reference.width, h = reference.height;
  const std::size_t n = reference.instances.size();
  for (std::size_t i = 0; i < n; ++i) {
    const double g = cells_.instance[i];
    if (p_delete_[i] > 0.0 && rng.uniform() < p_delete_[i]) {
      out.removed.push_back(static_cast<std::int32_t>(i));
      continue;
    }
    const Instance& ref = reference.instances[i];
    Instance in = ref;
    if (g < o_.lambda_rec) in.scale *= 1.0 - o_.scale_step * rng.uniform();
    else if (g > o_.lambda_inc) in.scale *= 1.0 + o_.scale_step * rng.uniform();
    in.scale = std::clamp(in.scale, o_.scale_min, o_.scale_max);
    perturb_instance(in, rng, perturbation_, w, h);
    if (in != ref) out.replaced.emplace_back(static_cast<std::int32_t>(i), in);
  }
  std::size_t count = n - out.removed.size();
  for (const auto& c : creatable_) {
    if (count >= static_cast<std::size_t>(o_.max_instances)) break;
    if (rng.uniform() < c.p) {
      out.added.push_back(random_instance(rng, c.x0, c.y0, c.x1, c.y1));
      ++count;
    }
  }
}

Pattern CellHeuristic::random_start(const Pattern& frame, int shape_count, std::uint64_t seed) const {
  return lp::random_start(frame, options_.initial_count, options_.range(), shape_count, seed);
}

RunSummary CellHeuristic::run(const Problem& problem, Pattern& inout, const Budget& budget, const Observers& observers) {
  if (inout.instances.empty()) inout = random_start(inout, static_cast<int>(problem.shapes.size()), problem.seed);
  CellHeuristicProposer proposer(options_, problem.objective, static_cast<int>(problem.shapes.size()), problem.seed);
  LoopSettings settings{name(), options_.candidates, problem.seed};
  return run_stochastic_loop(problem.objective, proposer, settings, inout, budget, observers);
}

}  // namespace lp
