#pragma once
// The paper's part-by-part heuristics: the difference image R = I - I' (guide minus render), and
// the accumulated difference index g_i = sum R / N_i of every evaluation cell, each in O(1) from
// a summed-area table of R.
#include <cstdint>
#include <vector>

#include "framework/image/image.h"
#include "framework/objective/instance_spans.h"
#include "framework/pattern/pattern.h"
#include "framework/render/raster.h"
#include "framework/shape/shape.h"

namespace lp {

class DifferenceMap {
 public:
  // R from a guide and a binary mask of the same size.
  void compute(const Image& guide, const std::vector<std::uint8_t>& mask);
  // R given per pixel (row-major, width x height), for objectives whose target and render are not
  // the guide and the binary mask (density: both blurred). z is the objective's value.
  void compute(int width, int height, const std::vector<double>& residual, double z);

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

// Working memory of the fused compute_cell_indices below: sized on first use, then reused, so
// a call allocates nothing once the image size and instance count have been seen.
struct CellScratch {
  RasterScratch raster;
  std::vector<PixelSpan> spans;     // one instance's spans
  std::vector<std::uint64_t> mask;  // binary render, one bit per pixel, rows of (w + 63) / 64 + 1
                                    // words; all zero between calls (rows are cleared as swept)
  bool mask_clean = false;          // false until a call has swept (and so cleared) every row
  std::vector<double> rows;         // 4 rolling rows of the summed-area table, (w + 1) each
  std::vector<double> corners;      // the lattice's corner values, (rows + 1) x (columns + 1)
  struct Cell {
    int x0, y0, x1, y1;
    double t00, t10, t01, t11;  // table at (x0, y0), (x1, y0), (x0, y1), (x1, y1)
  };
  std::vector<Cell> cells;            // one per instance
  std::vector<int> lattice_row;       // per table row: its index among the lattice's corner rows, or -1
  std::vector<int> bucket_start;      // per table row: first of its entries in `bucket`
  std::vector<std::uint32_t> bucket;  // instance cell corner rows: 2 i (top) or 2 i + 1 (bottom)
};

// The same indices, bit for bit, as compute_cell_indices(map, pattern, ...) with map computed
// from render_mask(pattern, shapes), in one pass and without the full table: the mask is
// rendered into the scratch as bits, then R's summed-area table is swept four rows at a time
// (the rows' running sums in SSE2 lanes, every addition in the order DifferenceMap::compute makes
// it) and only the table values at the cells' corners are kept. `guide` is 1-channel at the pattern's
// size. Does not compute z (the objective's evaluate() does that).
void compute_cell_indices(const Image& guide, const Pattern& pattern, const ShapeSet& shapes, int cell_size,
                          double instance_cell_factor, CellScratch& scratch, CellIndices& out);

// The instance cell of one instance, clipped: [x0, x1) x [y0, y1).
void instance_cell(const Instance& inst, double instance_cell_factor, int width, int height, int& x0, int& y0, int& x1,
                   int& y1);

// The difference image as the paper's Figure 4(c) shows it: blue where only the guide is light,
// red where only the pattern is, dim grey where they agree on light. 3 channels.
Image difference_picture(const Image& guide, const std::vector<std::uint8_t>& mask);

}  // namespace lp
