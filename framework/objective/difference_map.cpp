#include "framework/objective/difference_map.h"

#include <algorithm>
#include <cmath>

namespace lp {

void DifferenceMap::compute(const Image& guide, const std::vector<std::uint8_t>& mask) {
  width_ = guide.width;
  height_ = guide.height;
  const std::size_t stride = static_cast<std::size_t>(width_) + 1;
  table_.assign(stride * (height_ + 1), 0.0);
  double abs_sum = 0.0;
  for (int y = 0; y < height_; ++y) {
    const float* g = guide.row(y);
    const std::uint8_t* m = mask.data() + static_cast<std::size_t>(y) * width_;
    const double* above = table_.data() + static_cast<std::size_t>(y) * stride;
    double* here = table_.data() + static_cast<std::size_t>(y + 1) * stride;
    double run = 0.0;
    for (int x = 0; x < width_; ++x) {
      const double r = static_cast<double>(g[x]) - m[x];
      run += r;
      abs_sum += std::fabs(r);
      here[x + 1] = above[x + 1] + run;
    }
  }
  z_ = abs_sum / (static_cast<double>(width_) * height_);
}

double DifferenceMap::sum(int x0, int y0, int x1, int y1) const {
  x0 = std::clamp(x0, 0, width_);
  x1 = std::clamp(x1, 0, width_);
  y0 = std::clamp(y0, 0, height_);
  y1 = std::clamp(y1, 0, height_);
  if (x1 <= x0 || y1 <= y0) return 0.0;
  const std::size_t stride = static_cast<std::size_t>(width_) + 1;
  auto t = [&](int x, int y) { return table_[static_cast<std::size_t>(y) * stride + x]; };
  return t(x1, y1) - t(x0, y1) - t(x1, y0) + t(x0, y0);
}

double DifferenceMap::mean(int x0, int y0, int x1, int y1) const {
  x0 = std::clamp(x0, 0, width_);
  x1 = std::clamp(x1, 0, width_);
  y0 = std::clamp(y0, 0, height_);
  y1 = std::clamp(y1, 0, height_);
  const double n = static_cast<double>(x1 - x0) * (y1 - y0);
  return n > 0 ? sum(x0, y0, x1, y1) / n : 0.0;
}

void CellIndices::lattice_cell(int column, int row, int width, int height, int& x0, int& y0, int& x1, int& y1) const {
  x0 = column * cell_size;
  y0 = row * cell_size;
  x1 = std::min(width, x0 + cell_size);
  y1 = std::min(height, y0 + cell_size);
}

void instance_cell(const Instance& inst, double factor, int width, int height, int& x0, int& y0, int& x1, int& y1) {
  const double half = 0.5 * std::max(1.0, inst.scale * factor);
  auto to_int = [](double v, int hi) { return static_cast<int>(std::clamp(std::lround(v), -1L, static_cast<long>(hi) + 1)); };
  x0 = std::clamp(to_int(inst.x - half, width), 0, width);
  x1 = std::clamp(to_int(inst.x + half, width), 0, width);
  y0 = std::clamp(to_int(inst.y - half, height), 0, height);
  y1 = std::clamp(to_int(inst.y + half, height), 0, height);
}

CellIndices compute_cell_indices(const DifferenceMap& map, const Pattern& pattern, int cell_size,
                                 double instance_cell_factor) {
  CellIndices c;
  c.cell_size = std::max(1, cell_size);
  c.columns = (map.width() + c.cell_size - 1) / c.cell_size;
  c.rows = (map.height() + c.cell_size - 1) / c.cell_size;
  c.lattice.resize(static_cast<std::size_t>(c.columns) * c.rows);
  for (int r = 0; r < c.rows; ++r)
    for (int q = 0; q < c.columns; ++q) {
      int x0, y0, x1, y1;
      c.lattice_cell(q, r, map.width(), map.height(), x0, y0, x1, y1);
      c.lattice[static_cast<std::size_t>(r) * c.columns + q] = map.mean(x0, y0, x1, y1);
    }
  c.instance.resize(pattern.instances.size());
  for (std::size_t i = 0; i < pattern.instances.size(); ++i) {
    int x0, y0, x1, y1;
    instance_cell(pattern.instances[i], instance_cell_factor, map.width(), map.height(), x0, y0, x1, y1);
    c.instance[i] = map.mean(x0, y0, x1, y1);
  }
  return c;
}

Image difference_picture(const Image& guide, const std::vector<std::uint8_t>& mask) {
  Image out(guide.width, guide.height, 3);
  for (std::size_t i = 0; i < mask.size(); ++i) {
    const float g = guide.data[i], m = mask[i];
    const float r = g - m;
    const float agree = 0.35f * std::min(g, m);
    out.data[3 * i + 0] = agree + std::max(-r, 0.0f);
    out.data[3 * i + 1] = agree;
    out.data[3 * i + 2] = agree + std::max(r, 0.0f);
  }
  return out;
}

}  // namespace lp
