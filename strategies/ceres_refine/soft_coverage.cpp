#include "strategies/ceres_refine/soft_coverage.h"

#include <algorithm>
#include <cmath>

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include "framework/render/frame_renderer.h"

namespace lp {

namespace {

// Separable filter along rows (dx = 1) or columns of a w x h array, zero outside.
void filter(std::vector<float>& v, int w, int h, const std::vector<float>& kernel, int lo, bool rows) {
  std::vector<float> out(v.size(), 0.0f);
  const int n = static_cast<int>(kernel.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      float acc = 0.0f;
      for (int k = 0; k < n; ++k) {
        const int xx = rows ? x + lo + k : x, yy = rows ? y : y + lo + k;
        if (xx >= 0 && xx < w && yy >= 0 && yy < h) acc += kernel[k] * v[static_cast<std::size_t>(yy) * w + xx];
      }
      out[static_cast<std::size_t>(y) * w + x] = acc;
    }
  v.swap(out);
}

InstanceMask make_mask(const Instance& in, const ShapeSet& shapes, const SoftSettings& st, FrameRenderer& renderer) {
  const int f = st.downsample;
  const int half = static_cast<int>(std::ceil(0.9 * in.scale + f + 3.0 * st.blur + 2.0));
  InstanceMask m;
  m.x0 = in.x;
  m.y0 = in.y;
  m.s0 = in.scale;
  const int bx0 = static_cast<int>(std::floor(in.x)) - half, by0 = static_cast<int>(std::floor(in.y)) - half;
  Pattern local;
  local.width = local.height = 2 * half + 1;
  Instance moved = in;
  moved.x -= bx0;
  moved.y -= by0;
  local.instances.push_back(moved);
  Image cov;
  renderer.coverage(local, shapes, 4, cov);
  m.w = m.h = local.width;
  m.v.assign(cov.data.begin(), cov.data.end());
  // Box over a block: for odd f centred on pixel centres, for even f on the pixel corners.
  std::vector<float> box(static_cast<std::size_t>(f), 1.0f / static_cast<float>(f));
  const int box_lo = f % 2 ? -(f - 1) / 2 : -f / 2;
  filter(m.v, m.w, m.h, box, box_lo, true);
  filter(m.v, m.w, m.h, box, box_lo, false);
  if (st.blur > 0.0) {
    const int r = static_cast<int>(std::ceil(3.0 * st.blur));
    std::vector<float> g(static_cast<std::size_t>(2 * r + 1));
    double sum = 0.0;
    for (int k = -r; k <= r; ++k) sum += g[k + r] = static_cast<float>(std::exp(-0.5 * k * k / (st.blur * st.blur)));
    for (auto& x : g) x = static_cast<float>(x / sum);
    filter(m.v, m.w, m.h, g, -r, true);
    filter(m.v, m.w, m.h, g, -r, false);
  }
  m.origin_x = bx0 + (f % 2 ? 0.5 : 0.0);
  m.origin_y = by0 + (f % 2 ? 0.5 : 0.0);
  for (int y = 0; y < m.h; ++y)
    for (int x = 0; x < m.w; ++x)
      if (m.v[static_cast<std::size_t>(y) * m.w + x] > 0.0f)
        m.reach = std::max({m.reach, std::abs(m.origin_x + x - m.x0) + 1.0, std::abs(m.origin_y + y - m.y0) + 1.0});
  return m;
}

}  // namespace

double InstanceMask::sample(double px, double py, double& gx, double& gy) const {
  gx = gy = 0.0;
  const double fx = px - origin_x, fy = py - origin_y;
  if (!(fx >= 0.0 && fy >= 0.0 && fx < w - 1 && fy < h - 1)) return 0.0;
  const int i = static_cast<int>(fx), j = static_cast<int>(fy);
  const double tx = fx - i, ty = fy - j;
  const float* r0 = v.data() + static_cast<std::size_t>(j) * w + i;
  const float* r1 = r0 + w;
  const double a = r0[0], b = r0[1], c = r1[0], d = r1[1];
  gx = (1.0 - ty) * (b - a) + ty * (d - c);
  gy = (1.0 - tx) * (c - a) + tx * (d - b);
  return (1.0 - ty) * (a + tx * (b - a)) + ty * (c + tx * (d - c));
}

SoftModel build_soft_model(const Pattern& pattern, const ShapeSet& shapes, const Image& guide, const SoftSettings& st) {
  SoftModel m;
  m.settings = st;
  const int f = std::max(1, st.downsample);
  m.width = (pattern.width + f - 1) / f;
  m.height = (pattern.height + f - 1) / f;
  m.guide.assign(static_cast<std::size_t>(m.width) * m.height, 0.0f);
  for (int Y = 0; Y < m.height; ++Y)
    for (int X = 0; X < m.width; ++X) {
      double sum = 0.0;
      int n = 0;
      for (int y = Y * f; y < std::min(guide.height, (Y + 1) * f); ++y)
        for (int x = X * f; x < std::min(guide.width, (X + 1) * f); ++x) sum += guide.at(x, y), ++n;
      m.guide[static_cast<std::size_t>(Y) * m.width + X] = n ? static_cast<float>(sum / n) : 0.0f;
    }
  const auto& in = pattern.instances;
  m.masks.resize(in.size());
  tbb::enumerable_thread_specific<FrameRenderer> renderers;
  tbb::parallel_for(std::size_t{0}, in.size(),
                    [&](std::size_t i) { m.masks[i] = make_mask(in[i], shapes, st, renderers.local()); });

  const int T = std::max(1, st.tile);
  const int tx = (m.width + T - 1) / T, ty = (m.height + T - 1) / T;
  std::vector<SoftModel::Tile> grid(static_cast<std::size_t>(tx) * ty);
  for (int b = 0; b < ty; ++b)
    for (int a = 0; a < tx; ++a)
      grid[static_cast<std::size_t>(b) * tx + a] = {
          a * T, b * T, std::min(m.width, (a + 1) * T), std::min(m.height, (b + 1) * T), {}};
  for (std::size_t i = 0; i < in.size(); ++i) {
    // Footprint: the mask's reach once scaled up by the most allowed and moved by the most allowed.
    const InstanceMask& k = m.masks[i];
    const double reach = k.reach * (1.0 + st.max_scale_change) + st.max_offset + 1.0;
    const int X0 = static_cast<int>(std::floor((k.x0 - reach) / f)),
              X1 = static_cast<int>(std::floor((k.x0 + reach) / f)) + 1;
    const int Y0 = static_cast<int>(std::floor((k.y0 - reach) / f)),
              Y1 = static_cast<int>(std::floor((k.y0 + reach) / f)) + 1;
    for (int b = std::max(0, Y0 / T); b <= std::min(ty - 1, Y1 / T); ++b)
      for (int a = std::max(0, X0 / T); a <= std::min(tx - 1, X1 / T); ++a)
        if (X1 > 0 && Y1 > 0 && X0 < m.width && Y0 < m.height)
          grid[static_cast<std::size_t>(b) * tx + a].instances.push_back(static_cast<int>(i));
  }
  for (auto& t : grid)
    if (!t.instances.empty()) m.tiles.push_back(std::move(t));
  return m;
}

void tile_residuals(const SoftModel& model, const SoftModel::Tile& tile, const double* s, const double* x,
                    const double* y, double* residuals, double* jacobian) {
  const int f = std::max(1, model.settings.downsample);
  const std::size_t n = tile.instances.size();
  std::vector<double> c(n), ds(n), dx(n), dy(n), before(n + 1), after(n + 1);
  const int tw = tile.x1 - tile.x0;
  for (int Y = tile.y0; Y < tile.y1; ++Y)
    for (int X = tile.x0; X < tile.x1; ++X) {
      const double qx = (X + 0.5) * f, qy = (Y + 0.5) * f;
      for (std::size_t j = 0; j < n; ++j) {
        const InstanceMask& m = model.masks[tile.instances[j]];
        const double k = m.s0 / s[j];
        const double rx = qx - x[j], ry = qy - y[j];
        double gx, gy;
        c[j] = std::clamp(m.sample(m.x0 + rx * k, m.y0 + ry * k, gx, gy), 0.0, 1.0);
        // d/ds of c0 + (q - c) s0 / s is -(q - c) s0 / s^2; d/dc is -s0 / s.
        ds[j] = -(gx * rx + gy * ry) * k / s[j];
        dx[j] = -gx * k;
        dy[j] = -gy * k;
      }
      before[0] = 1.0;
      for (std::size_t j = 0; j < n; ++j) before[j + 1] = before[j] * (1.0 - c[j]);
      after[n] = 1.0;
      for (std::size_t j = n; j-- > 0;) after[j] = after[j + 1] * (1.0 - c[j]);
      const double cov = 1.0 - before[n];
      const double g = model.guide[static_cast<std::size_t>(Y) * model.width + X];
      const double r = std::sqrt(g * (1.0 - cov) + cov * (1.0 - g) + model.settings.epsilon);
      const std::size_t row = static_cast<std::size_t>(Y - tile.y0) * tw + (X - tile.x0);
      residuals[row] = r;
      if (!jacobian) continue;
      const double de = (1.0 - 2.0 * g) / (2.0 * r);
      double* jr = jacobian + row * 3 * n;
      for (std::size_t j = 0; j < n; ++j) {
        const double dc = de * before[j] * after[j + 1];  // d cov / d c_j = prod over the others of (1 - c)
        jr[3 * j] = dc * ds[j];
        jr[3 * j + 1] = dc * dx[j];
        jr[3 * j + 2] = dc * dy[j];
      }
    }
}

double soft_cost(const SoftModel& model, const std::vector<Instance>& placement) {
  double total = 0.0;
  std::vector<double> s, x, y, r;
  for (const auto& t : model.tiles) {
    s.clear(), x.clear(), y.clear();
    for (int i : t.instances) s.push_back(placement[i].scale), x.push_back(placement[i].x), y.push_back(placement[i].y);
    r.resize(static_cast<std::size_t>(t.x1 - t.x0) * (t.y1 - t.y0));
    tile_residuals(model, t, s.data(), x.data(), y.data(), r.data(), nullptr);
    for (double v : r) total += v * v;
  }
  return total;
}

}  // namespace lp
