#include "strategies/common/cell_proposer.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "framework/core/error.h"
#include "framework/core/option_reader.h"
#include "strategies/common/options.h"

namespace lp {

double create_probability(double g, double lambda_cre) {
  return g > lambda_cre ? std::min(1.0, (g - lambda_cre) / (1.0 - lambda_cre)) : 0.0;
}

double delete_probability(double g, double lambda_del) {
  return g < lambda_del ? std::min(1.0, (g - lambda_del) / (-1.0 - lambda_del)) : 0.0;
}

CellHeuristicOptions CellHeuristicOptions::from_json(const Json& block, const std::string& source,
                                                     const std::string& pointer) {
  auto o = read_options<CellHeuristicOptions>(block, source, pointer, {"type"});
  o.validate(source, pointer);
  return o;
}

void CellHeuristicOptions::validate(const std::string& source, const std::string& pointer) const {
  auto bad = [&](const char* key, double v, const std::string& what) { fail_option(source, pointer, key, v, what); };
  auto both = [](const char* a, double va, const char* b, double vb) {
    return std::string(" (") + a + " = " + quote_number(va) + ", " + b + " = " + quote_number(vb) + ")";
  };
  if (!(lambda_del > -1.0 && lambda_del <= lambda_rec))
    bad("lambda_del", lambda_del,
        "must satisfy -1 < lambda_del <= lambda_rec <= 0 (lambda_rec = " + quote_number(lambda_rec) + ")");
  if (!(lambda_rec <= 0.0))
    bad("lambda_rec", lambda_rec,
        "must satisfy lambda_del <= lambda_rec <= 0 <= lambda_inc" +
            both("lambda_del", lambda_del, "lambda_inc", lambda_inc));
  if (!(lambda_inc >= 0.0 && lambda_inc <= lambda_cre))
    bad("lambda_inc", lambda_inc,
        "must satisfy 0 <= lambda_inc <= lambda_cre < 1 (lambda_cre = " + quote_number(lambda_cre) + ")");
  if (!(lambda_cre < 1.0))
    bad("lambda_cre", lambda_cre,
        "must satisfy lambda_inc <= lambda_cre < 1 (lambda_inc = " + quote_number(lambda_inc) + ")");
  MoveOptions::validate(source, pointer);
}

CellHeuristicProposer::CellHeuristicProposer(const CellHeuristicOptions& options, const Objective& objective,
                                             int shape_count, std::uint64_t seed)
    : o_(options), perturbation_(options.perturbation()), objective_(objective), scratch_(objective.make_scratch()),
      shape_count_(shape_count), seed_(seed) {
  if (!objective.has_residual())
    throw std::invalid_argument("the cell heuristics need an objective with a difference image R");
}

void CellHeuristicProposer::prepare(const Pattern& reference, double, const ReferenceState*) {
  objective_.cell_indices(reference, o_.cell_size, o_.instance_cell_factor, *scratch_, cells_);
  p_delete_.resize(cells_.instance.size());
  for (std::size_t i = 0; i < cells_.instance.size(); ++i)
    p_delete_[i] = delete_probability(cells_.instance[i], o_.lambda_del);
  creatable_.clear();
  for (int r = 0; r < cells_.rows; ++r)
    for (int q = 0; q < cells_.columns; ++q) {
      const double p =
          create_probability(cells_.lattice[static_cast<std::size_t>(r) * cells_.columns + q], o_.lambda_cre);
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

}  // namespace lp
