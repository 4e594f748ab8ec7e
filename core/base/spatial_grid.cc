#include "core/base/spatial_grid.h"

namespace camx {

void SpatialGrid::build(const float* x, const float* y, int n, float cell) {
  n_ = n;
  if (n == 0) return;
  float xmin = x[0], xmax = x[0], ymin = y[0], ymax = y[0];
  for (int i = 1; i < n; ++i) {
    xmin = std::min(xmin, x[i]);
    xmax = std::max(xmax, x[i]);
    ymin = std::min(ymin, y[i]);
    ymax = std::max(ymax, y[i]);
  }
  // larger cells keep queries correct; cap the cell count for points spread very far apart
  const float max_cells = 1 << 22;
  while (((xmax - xmin) / cell + 1) * ((ymax - ymin) / cell + 1) > max_cells) cell *= 2;
  x0_ = xmin;
  y0_ = ymin;
  inv_cell_ = 1.0f / cell;
  nx_ = static_cast<int>((xmax - xmin) * inv_cell_) + 1;
  ny_ = static_cast<int>((ymax - ymin) * inv_cell_) + 1;
  start_.assign(static_cast<size_t>(nx_) * ny_ + 1, 0);
  cell_of_.resize(n);
  for (int i = 0; i < n; ++i) {
    const int cx = std::min(static_cast<int>((x[i] - x0_) * inv_cell_), nx_ - 1);
    const int cy = std::min(static_cast<int>((y[i] - y0_) * inv_cell_), ny_ - 1);
    cell_of_[i] = cy * nx_ + cx;
    ++start_[cell_of_[i] + 1];
  }
  for (size_t c = 1; c < start_.size(); ++c) start_[c] += start_[c - 1];
  items_.resize(n);
  cursor_.assign(start_.begin(), start_.end() - 1);
  for (int i = 0; i < n; ++i) items_[cursor_[cell_of_[i]]++] = i;
}

}  // namespace camx
