#pragma once
// The paper's part-by-part heuristics: the difference image R = I - I' (guide minus render), and
// the accumulated difference index g_i = sum R / N_i of every evaluation cell, each in O(1) from
// a summed-area table of R.
#include <cstdint>
#include <vector>

#include "framework/image/image.h"
#include "framework/pattern/pattern.h"
#include "framework/shape/shape.h"

namespace lp {

class DifferenceMap {
 public:
  // R from a guide and a binary mask of the same size.
  void compute(const Image& guide, const std::vector<std::uint8_t>& mask);

  int width() const { return width_; }
  int height() const { return height_; }
  // sum of R over [x0, x1) x [y0, y1), clipped to the image.
  double sum(int x0, int y0, int x1, int y1) const;
  // Mean of R over the clipped rectangle (0 when it is empty).
  double mean(int x0, int y0, int x1, int y1) const;
  // z of the render the map was computed from.
  double z() const { return z_; }

 private:
  int width_ = 0, height_ = 0;
  std::vector<double> table_;  // (w + 1) x (h + 1), table(x, y) = sum of R over [0, x) x [0, y)
  double z_ = 0.0;
};

// The evaluation lattice: square cells of `cell_size` pixels tiling the image (the last row and
// column of cells are clipped), and one instance cell per instance: a square of side
// max(1, scale * instance_cell_factor) centred on the instance, clipped to the image.
struct CellIndices {
  int cell_size = 0;
  int columns = 0, rows = 0;
  std::vector<double> lattice;   // rows x columns, g of each lattice cell
  std::vector<double> instance;  // g of each instance's cell, in pattern order
  // The pixel rectangle of lattice cell (column, row).
  void lattice_cell(int column, int row, int width, int height, int& x0, int& y0, int& x1, int& y1) const;
};

CellIndices compute_cell_indices(const DifferenceMap& map, const Pattern& pattern, int cell_size,
                                 double instance_cell_factor = 1.0);

// The instance cell of one instance, clipped: [x0, x1) x [y0, y1).
void instance_cell(const Instance& inst, double instance_cell_factor, int width, int height, int& x0, int& y0, int& x1,
                   int& y1);

// The difference image as the paper's Figure 4(c) shows it: blue where only the guide is light,
// red where only the pattern is, dim grey where they agree on light. 3 channels.
Image difference_picture(const Image& guide, const std::vector<std::uint8_t>& mask);

}  // namespace lp
