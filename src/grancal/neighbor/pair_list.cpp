#include "grancal/neighbor/pair_list.hpp"

#include <omp.h>

#include <algorithm>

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
  // One cell search: each thread appends the partners of its contiguous slots to its own
  // buffer and counts them per slot; the buffers are then joined in slot order.
#pragma omp parallel if (n > 500)
  {
    const int tid = omp_get_thread_num(), nt = omp_get_num_threads();
#pragma omp single
    list.found.resize(static_cast<std::size_t>(nt));
    std::vector<int>& found = list.found[static_cast<std::size_t>(tid)];
    found.clear();
    const int lo = static_cast<int>(static_cast<long long>(n) * tid / nt), hi = static_cast<int>(static_cast<long long>(n) * (tid + 1) / nt);
    for (int i = lo; i < hi; ++i) {
      const std::size_t before = found.size();
      for_each_near(p, grid, skin, i, [&](int j) { found.push_back(j); });
      list.offset[static_cast<std::size_t>(i) + 1] = static_cast<int>(found.size() - before);
    }
#pragma omp barrier
#pragma omp single
    {
      for (int i = 0; i < n; ++i) list.offset[i + 1] += list.offset[i];
      const auto total = static_cast<std::size_t>(list.offset[n]);
      list.partner.resize(total);
      list.history.resize(total);
      list.touching.resize(total);
    }
    // implicit barrier: the offsets are complete
    std::copy(found.begin(), found.end(), list.partner.begin() + list.offset[lo]);
    for (int i = lo; i < hi; ++i) {
      const int old_i = old_slot.empty() ? i : old_slot[i];
      for (int k = list.offset[i]; k < list.offset[i + 1]; ++k) {
        PairHistory h{};
        list.touching[k] = carry.find(old_i, p.id[list.partner[k]], h) ? 1 : 0;
        list.history[k] = h;
      }
    }
  }
}

}  // namespace grancal
