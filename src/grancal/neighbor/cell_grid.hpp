#pragma once
// Uniform cell grid over the particles' bounding box. Cells are at least as wide as the
// largest interaction range (2 R_max + skin), so every neighbour of a particle lies in its own
// or one of the 26 surrounding cells.
#include <vector>

#include "grancal/core/vec3.hpp"

namespace grancal {

class CellGrid {
 public:
  // Sizes the grid for the points x with cells of at least min_cell_size; caps the cell
  // count near max_cells by growing the cells (sparse scenes).
  void setup(const std::vector<Vec3>& x, double min_cell_size, long max_cells);
  int cell_of(const Vec3& p) const;
  int nx() const { return n_[0]; }
  int ny() const { return n_[1]; }
  int nz() const { return n_[2]; }
  int cells() const { return n_[0] * n_[1] * n_[2]; }
  int index(int ix, int iy, int iz) const { return (iz * n_[1] + iy) * n_[0] + ix; }
  void coords(int c, int& ix, int& iy, int& iz) const {
    ix = c % n_[0];
    iy = (c / n_[0]) % n_[1];
    iz = c / (n_[0] * n_[1]);
  }
  double cell_size() const { return h_; }

  // Counting sort of the points into cells. After bin(): the points of cell c are
  // order()[start()[c] .. start()[c+1]) (indices into x), and cell_index()[i] is i's cell.
  void bin(const std::vector<Vec3>& x);
  const std::vector<int>& order() const { return order_; }
  const std::vector<int>& start() const { return start_; }
  const std::vector<int>& cell_index() const { return cell_; }

 private:
  Vec3 lo_;
  double h_ = 1.0, inv_h_ = 1.0;
  int n_[3] = {1, 1, 1};
  std::vector<int> cell_, start_, order_;
};

}  // namespace grancal
