#pragma once
// Verlet pair list with a skin, stored as compressed rows: the partners of particle i are
// partner[offset[i] .. offset[i+1]). Each pair appears once, owned by the particle with the
// smaller stable id, so a pair has the same owner whatever the order of the arrays; its
// contact history (tangential spring s and rolling spring M, PHYSICS.md) sits beside it.
#include <cstdint>
#include <vector>

#include "grancal/contact/history.hpp"
#include "grancal/core/vec3.hpp"
#include "grancal/neighbor/cell_grid.hpp"
#include "grancal/particles/particle_store.hpp"

namespace grancal {

struct PairList {
  std::vector<int> offset{0};
  std::vector<int> partner;
  std::vector<PairHistory> history;
  std::vector<std::uint8_t> touching;  // in contact at the last force evaluation
  // work space of build_pair_list: each thread's partners before they are joined
  std::vector<std::vector<int>> found;

  int owners() const { return static_cast<int>(offset.size()) - 1; }
  int entries() const { return static_cast<int>(partner.size()); }
  int contacts() const;
};

// Contact histories of the touching pairs of a list, kept while the list is rebuilt: indexed
// by the owner's slot at the time of collect().
class HistoryCarry {
 public:
  void collect(const PairList& list, const std::vector<ParticleId>& id);
  // History of the pair (owner, partner) if it was touching; old_owner_slot < 0 means new.
  bool find(int old_owner_slot, ParticleId partner_id, PairHistory& out) const {
    if (old_owner_slot < 0 || old_owner_slot + 1 >= static_cast<int>(offset_.size())) return false;
    for (int k = offset_[old_owner_slot]; k < offset_[old_owner_slot + 1]; ++k)
      if (partner_id_[k] == partner_id) { out = history_[k]; return true; }
    return false;
  }
  int size() const { return static_cast<int>(partner_id_.size()); }

 private:
  std::vector<int> offset_;
  std::vector<ParticleId> partner_id_;
  std::vector<PairHistory> history_;
};

// Builds the pair list of all pairs closer than R_i + R_j + skin. The grid must have been
// binned on x in the current order. old_slot[i] maps current slot i to its slot when carry
// was collected (-1 for particles added since); histories of pairs still listed carry over.
void build_pair_list(const ParticleStore& p, const CellGrid& grid, double skin, const HistoryCarry& carry,
                     const std::vector<int>& old_slot, PairList& list);

}  // namespace grancal
