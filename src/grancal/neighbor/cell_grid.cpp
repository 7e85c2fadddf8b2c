#include "grancal/neighbor/cell_grid.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace grancal {

void CellGrid::setup(const std::vector<Vec3>& x, double min_cell_size, long max_cells) {
  Vec3 lo{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), std::numeric_limits<double>::max()};
  Vec3 hi = -lo;
  for (const Vec3& p : x) {
    lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
    hi = {std::max(hi.x, p.x), std::max(hi.y, p.y), std::max(hi.z, p.z)};
  }
  if (x.empty()) lo = hi = Vec3{};
  h_ = min_cell_size;
  long total = 0;
  for (;;) {
    total = 1;
    for (int d = 0; d < 3; ++d) {
      n_[d] = std::max(1, static_cast<int>(std::floor((hi[d] - lo[d]) / h_)) + 1);
      total *= n_[d];
    }
    if (total <= std::max(max_cells, 1L)) break;
    h_ *= 1.26;  // ~ doubles the cell volume each try
  }
  inv_h_ = 1.0 / h_;
  lo_ = lo;
}

int CellGrid::cell_of(const Vec3& p) const {
  int i[3];
  for (int d = 0; d < 3; ++d) i[d] = std::clamp(static_cast<int>((p[d] - lo_[d]) * inv_h_), 0, n_[d] - 1);
  return index(i[0], i[1], i[2]);
}

void CellGrid::bin(const std::vector<Vec3>& x) {
  const int n = static_cast<int>(x.size());
  cell_.resize(x.size());
  start_.assign(static_cast<std::size_t>(cells()) + 1, 0);
  for (int i = 0; i < n; ++i) {
    cell_[i] = cell_of(x[i]);
    ++start_[cell_[i] + 1];
  }
  for (int c = 0; c < cells(); ++c) start_[c + 1] += start_[c];
  order_.resize(x.size());
  std::vector<int> fill(start_.begin(), start_.end() - 1);
  for (int i = 0; i < n; ++i) order_[fill[cell_[i]]++] = i;
}

}  // namespace grancal
