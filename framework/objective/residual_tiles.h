#pragma once
// Sums of the difference image R = target - render over fixed square tiles, kept up to date by
// an objective's apply_change() so a strategy can aim new instances where light is missing
// without recomputing anything over the whole image (the paper's creation heuristic, at tile
// granularity). Values are in the objective's units: R of one pixel is in [-unit, unit].
#include <cstdint>
#include <vector>

namespace lp {

struct ResidualTiles {
  int tile = 16;  // side, pixels; the last row and column of tiles are clipped to the image
  int columns = 0, rows = 0;
  int width = 0, height = 0;
  double unit = 1.0;
  std::vector<std::int64_t> sum;  // rows x columns

  void reset(int w, int h, int tile_side, double units) {
    tile = tile_side, width = w, height = h, unit = units;
    columns = (w + tile - 1) / tile, rows = (h + tile - 1) / tile;
    sum.assign(static_cast<std::size_t>(columns) * rows, 0);
  }
  int index(int x, int y) const { return (y / tile) * columns + x / tile; }
  // The tile's pixel rectangle [x0, x1) x [y0, y1).
  void bounds(int t, int& x0, int& y0, int& x1, int& y1) const {
    x0 = (t % columns) * tile, y0 = (t / columns) * tile;
    x1 = x0 + tile < width ? x0 + tile : width;
    y1 = y0 + tile < height ? y0 + tile : height;
  }
  // Mean R of tile t, in [-1, 1].
  double mean(int t) const {
    int x0, y0, x1, y1;
    bounds(t, x0, y0, x1, y1);
    return static_cast<double>(sum[static_cast<std::size_t>(t)]) / (unit * (x1 - x0) * (y1 - y0));
  }
};

}  // namespace lp
