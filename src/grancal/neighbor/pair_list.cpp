#include "grancal/neighbor/pair_list.hpp"

#include <omp.h>

namespace grancal {

int PairList::contacts() const {
  int n = 0;
  for (std::uint8_t t : touching) n += t;
  return n;
}

void HistoryCarry::collect(const PairList& list, const std::vector<ParticleId>& id) {
  const int owners = list.owners();
  offset_.assign(static_cast<std::size_t>(owners) + 1, 0);
  partner_id_.clear();
  history_.clear();
  for (int i = 0; i < owners; ++i) {
    for (int k = list.offset[i]; k < list.offset[i + 1]; ++k) {
      if (!list.touching[k]) continue;
      partner_id_.push_back(id[list.partner[k]]);
      history_.push_back(list.history[k]);
    }
    offset_[i + 1] = static_cast<int>(partner_id_.size());
  }
}

namespace {

// Calls visit(j) for every j with id[j] > id[i] within R_i + R_j + skin of i.
template <typename Visit>
inline void for_each_near(const ParticleStore& p, const CellGrid& grid, double skin, int i, Visit&& visit) {
  const Vec3 xi = p.x[i];
  const double ri = p.radius[i] + skin;
  const ParticleId idi = p.id[i];
  int cx, cy, cz;
  grid.coords(grid.cell_index()[i], cx, cy, cz);
  const auto& order = grid.order();
  const auto& start = grid.start();
  for (int iz = cz > 0 ? cz - 1 : 0; iz <= cz + 1 && iz < grid.nz(); ++iz)
    for (int iy = cy > 0 ? cy - 1 : 0; iy <= cy + 1 && iy < grid.ny(); ++iy) {
      const int row = grid.index(0, iy, iz);
      const int x0 = cx > 0 ? cx - 1 : 0, x1 = cx + 1 < grid.nx() ? cx + 1 : cx;
      // cells x0..x1 of one row are contiguous in the binned order
      for (int s = start[row + x0]; s < start[row + x1 + 1]; ++s) {
        const int j = order[s];
        if (p.id[j] <= idi) continue;
        const double cut = ri + p.radius[j];
        if (norm2(xi - p.x[j]) < cut * cut) visit(j);
      }
    }
}

}  // namespace

void build_pair_list(const ParticleStore& p, const CellGrid& grid, double skin, const HistoryCarry& carry,
                     const std::vector<int>& old_slot, PairList& list) {
  const int n = p.size();
  list.offset.assign(static_cast<std::size_t>(n) + 1, 0);
#pragma omp parallel for schedule(static) if (n > 500)
  for (int i = 0; i < n; ++i) {
    int count = 0;
    for_each_near(p, grid, skin, i, [&](int) { ++count; });
    list.offset[i + 1] = count;
  }
  for (int i = 0; i < n; ++i) list.offset[i + 1] += list.offset[i];
  const auto total = static_cast<std::size_t>(list.offset[n]);
  list.partner.resize(total);
  list.history.resize(total);
  list.touching.resize(total);
#pragma omp parallel for schedule(static) if (n > 500)
  for (int i = 0; i < n; ++i) {
    int k = list.offset[i];
    const int old_i = old_slot.empty() ? i : old_slot[i];
    for_each_near(p, grid, skin, i, [&](int j) {
      list.partner[k] = j;
      PairHistory h{};
      list.touching[k] = carry.find(old_i, p.id[j], h) ? 1 : 0;
      list.history[k] = h;
      ++k;
    });
  }
}

}  // namespace grancal
