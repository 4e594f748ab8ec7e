// A uniform grid over 2-D points for neighbour queries in O(N): points are binned into square
// cells of a side at least the query radius, so a query visits the 3 x 3 cells around it.
#pragma once

#include <algorithm>
#include <cmath>
#include <vector>

namespace camx {

class SpatialGrid {
 public:
  // points (x[i], y[i]), i < n; cell >= the largest radius that will be queried
  void build(const float* x, const float* y, int n, float cell);

  // calls f(i) for every point i in the cells around (px, py); the caller checks the distance
  template <class F>
  void for_each_near(float px, float py, F&& f) const {
    if (n_ == 0) return;
    const int cx = cell_coord(px, x0_), cy = cell_coord(py, y0_);
    const int xlo = std::max(cx - 1, 0), xhi = std::min(cx + 1, nx_ - 1);
    const int ylo = std::max(cy - 1, 0), yhi = std::min(cy + 1, ny_ - 1);
    for (int gy = ylo; gy <= yhi; ++gy) {
      for (int gx = xlo; gx <= xhi; ++gx) {
        const int c = gy * nx_ + gx;
        for (int k = start_[c]; k < start_[c + 1]; ++k) f(items_[k]);
      }
    }
  }

  int size() const { return n_; }

 private:
  int cell_coord(float p, float origin) const {
    const float c = std::floor((p - origin) * inv_cell_);
    // clamp far outside points to one cell beyond the grid so the 3 x 3 window stays correct
    return static_cast<int>(std::clamp(c, -2.0f, static_cast<float>(std::max(nx_, ny_) + 1)));
  }

  int n_ = 0, nx_ = 0, ny_ = 0;
  float x0_ = 0, y0_ = 0, inv_cell_ = 1;
  std::vector<int> start_;    // (nx * ny + 1) first item of each cell
  std::vector<int> items_;    // (n) point indices, ascending within a cell
  std::vector<int> cell_of_;  // (n) cell of each point
  std::vector<int> cursor_;   // (nx * ny) write position per cell while binning
};

}  // namespace camx
