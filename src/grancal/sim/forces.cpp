// Force evaluation: gravity, particle pairs from the Verlet list, primitive walls, meshes.
// Threads: each thread owns a contiguous range of particle slots (cell-sorted, so a region
// of space), evaluates the pairs those particles own and their walls, writes the forces of
// its own range directly, and queues what it owes to particles of other ranges (pairs
// across a range boundary); each thread then adds what the others owe to its range. No two
// threads write one particle, and no full-size buffer per thread is needed. Results differ
// between thread counts only by summation order (round-off). Pair contacts and the plane
// and cylinder walls' contacts go through the batched SIMD law (contact/hertz_mindlin_batch.hpp);
// mesh contacts through the scalar one. In a step, each thread then gives its own slots the
// second half-kick of velocity Verlet (compute_forces_and_kick).
#include <omp.h>

#include <algorithm>

#include "grancal/contact/hertz_mindlin.hpp"
#include "grancal/core/work_split.hpp"
#include "grancal/integrate/verlet.hpp"
#include "grancal/mesh/motion.hpp"
#include "grancal/sim/step.hpp"

namespace grancal {
namespace {

struct Accumulator {
  Vec3* f;
  Vec3* t;
  WallLoad* walls;
};

// One particle against one wall feature: en points from the wall into the particle, delta > 0,
// contact the point on the wall surface, wall_v the wall's velocity there, wall_w its
// angular velocity vector. Adds the load on the wall to acc.walls[wall].
template <RollingModel R, bool Limit>
inline void wall_contact(const Model& model, ParticleStore& p, int i, int wall_type, const Vec3& en, double delta,
                         const Vec3& contact, const Vec3& wall_v, const Vec3& wall_w, const Vec3& wall_ref,
                         const Vec3& wall_axis, PairHistory& history, Accumulator& acc, int wall, bool update_history) {
  const double ri = p.radius[i];
  contact::Kinematics k;
  k.en = en;
  k.delta = delta;
  k.r_star = ri;                  // wall of infinite radius and mass
  k.m_star = p.mass[i];
  k.c_i = ri - 0.5 * delta;
  k.c_j = 0.0;
  k.vr = p.v[i] - wall_v;
  k.w_lever = p.w[i] * k.c_i;     // vtr = vt - c_i w_i x en
  k.wr = model.law.wall_rolling_relative ? p.w[i] - wall_w : p.w[i];
  PairHistory h = history;
  const contact::Result r = contact::hertz_mindlin<R, Limit>(model.pairs(p.type[i], wall_type), k, model.dt, h);
  if (update_history) history = h;
  acc.f[i] += r.force_i;
  acc.t[i] += r.torque_i;
  WallLoad& load = acc.walls[wall];
  load.force -= r.force_i;
  // the wall receives -F at the contact point and the reaction of the rolling couple (torque_j)
  const Vec3 tw = cross(contact - wall_ref, -r.force_i) + r.torque_j;
  load.torque += tw;
  load.axial_torque += dot(tw, wall_axis);
}

// Pads lanes [count, padded) of a batch with copies of lane 0 (their results are not used).
void pad_batch(contact::PairBatch& b, int count, int padded) {
  for (int a = count; a < padded; ++a) {
    for (double* v : {b.dx, b.dy, b.dz, b.vx, b.vy, b.vz, b.wix, b.wiy, b.wiz, b.wjx, b.wjy, b.wjz, b.ri, b.rj,
                      b.mi, b.mj, b.delta, b.y_star, b.g_star, b.damp_n, b.damp_t, b.mu, b.mu_r, b.sx, b.sy, b.sz,
                      b.rx, b.ry, b.rz})
      v[a] = v[0];
  }
}

// The queued wall contacts through the batched law (Wall = true), then their forces,
// torques, histories and the walls' loads, in the order they were queued.
template <RollingModel R, bool Limit>
[[gnu::noinline]] void flush_walls(const Model& model, ThreadScratch& sc, Accumulator& acc, bool update_history) {
  const int count = sc.wall_count;
  if (count == 0) return;
  sc.wall_count = 0;
  contact::PairBatch& b = *sc.wall_batch;
  const int padded = (count + 7) / 8 * 8;
  pad_batch(b, count, padded);
  contact::hertz_mindlin_batch<R, Limit, true>(b, padded, model.dt);
  for (int a = 0; a < count; ++a) {
    const WallLane& l = sc.wall_lanes[a];
    if (update_history) *l.history = {{b.sx[a], b.sy[a], b.sz[a]}, {b.rx[a], b.ry[a], b.rz[a]}};
    const Vec3 f{b.fx[a], b.fy[a], b.fz[a]};
    acc.f[l.i] += f;
    acc.t[l.i] += Vec3{b.tix[a], b.tiy[a], b.tiz[a]};
    WallLoad& load = acc.walls[l.wall];
    load.force -= f;
    // the wall receives -F at the contact point and the reaction of the rolling couple (torque_j)
    const Vec3 tw = cross(l.contact - l.ref, -f) + Vec3{b.tjx[a], b.tjy[a], b.tjz[a]};
    load.torque += tw;
    load.axial_torque += dot(tw, l.axis);
  }
}

// Queues particle i's contact with a plane or cylinder wall for the batched law; the
// arguments are those of wall_contact.
template <RollingModel R, bool Limit>
inline void queue_wall_contact(const Model& model, State& s, ThreadScratch& sc, Accumulator& acc, int i, int wall_type,
                               const Vec3& en, double delta, const Vec3& contact, const Vec3& wall_v,
                               const Vec3& wall_w, const Vec3& wall_ref, const Vec3& wall_axis, PairHistory& history,
                               int wall, bool update_history) {
  const ParticleStore& p = s.particles;
  contact::PairBatch& b = *sc.wall_batch;
  const int a = sc.wall_count;
  const Vec3 vr = p.v[i] - wall_v;
  const Vec3 wj = model.law.wall_rolling_relative ? wall_w : Vec3{};  // w_r = w_i - w_j
  b.dx[a] = en.x; b.dy[a] = en.y; b.dz[a] = en.z;
  b.delta[a] = delta;
  b.vx[a] = vr.x; b.vy[a] = vr.y; b.vz[a] = vr.z;
  b.wix[a] = p.w[i].x; b.wiy[a] = p.w[i].y; b.wiz[a] = p.w[i].z;
  b.wjx[a] = wj.x; b.wjy[a] = wj.y; b.wjz[a] = wj.z;
  b.ri[a] = p.radius[i]; b.mi[a] = p.mass[i];
  b.rj[a] = 0.0; b.mj[a] = 0.0;  // not used by the wall law
  const PairConstants& c = model.pairs(p.type[i], wall_type);
  b.y_star[a] = c.y_star; b.g_star[a] = c.g_star; b.damp_n[a] = c.damp_n;
  b.damp_t[a] = c.damp_t; b.mu[a] = c.mu; b.mu_r[a] = c.mu_r;
  b.sx[a] = history.shear.x; b.sy[a] = history.shear.y; b.sz[a] = history.shear.z;
  b.rx[a] = history.roll.x; b.ry[a] = history.roll.y; b.rz[a] = history.roll.z;
  sc.wall_lanes[a] = {i, wall, &history, contact, wall_ref, wall_axis};
  if (++sc.wall_count == contact::batch_capacity) flush_walls<R, Limit>(model, sc, acc, update_history);
}

template <RollingModel R, bool Limit>
inline void plane_contacts(const Model& model, State& s, ThreadScratch& sc, int i, Accumulator& acc,
                           bool update_history) {
  ParticleStore& p = s.particles;
  const int slots = model.wall_slots();
  for (int q = 0; q < static_cast<int>(model.planes.size()); ++q) {
    const PlaneWall& w = model.planes[q];
    const std::size_t slot = static_cast<std::size_t>(i) * slots + q;
    const double dist = dot(p.x[i] - w.point, w.normal);
    const double delta = p.radius[i] - dist;
    if (delta <= 0.0) {
      if (s.wall_touching[slot]) { s.wall_touching[slot] = 0; s.wall_history[slot] = {}; }
      continue;
    }
    s.wall_touching[slot] = 1;
    const Vec3 contact = p.x[i] - w.normal * dist;
    const Vec3 wall_w = w.normal * w.spin.omega_at(s.time);
    const Vec3 wall_v = cross(wall_w, contact - w.point);
    queue_wall_contact<R, Limit>(model, s, sc, acc, i, w.type, w.normal, delta, contact, wall_v, wall_w, w.point,
                                 w.normal, s.wall_history[slot], q, update_history);
  }
}

template <RollingModel R, bool Limit>
inline void cylinder_contacts(const Model& model, State& s, ThreadScratch& sc, int i, Accumulator& acc,
                              bool update_history) {
  ParticleStore& p = s.particles;
  const int slots = model.wall_slots();
  const int planes = static_cast<int>(model.planes.size());
  for (int c = 0; c < static_cast<int>(model.cylinders.size()); ++c) {
    const CylinderWall& w = model.cylinders[c];
    const int wall = planes + c;
    const std::size_t base = static_cast<std::size_t>(i) * slots + planes + cylinder_slots * c;
    const Vec3 rel = p.x[i] - w.center;
    const double axial = dot(rel, w.axis);
    const Vec3 radial = rel - w.axis * axial;
    const double r = norm(radial);
    const double ri = p.radius[i];
    const Vec3 wall_w = w.axis * w.spin.omega_at(s.time);
    // side: inner surface at distance `radius` from the axis
    {
      const double delta = ri + r - w.radius;
      const std::size_t slot = base;
      if (delta > 0.0 && r > 0.0 && (!w.caps || std::abs(axial) < w.half_length)) {
        s.wall_touching[slot] = 1;
        const Vec3 out = radial / r;
        const Vec3 contact = w.center + w.axis * axial + out * w.radius;
        queue_wall_contact<R, Limit>(model, s, sc, acc, i, w.type, -out, delta, contact,
                                     cross(wall_w, contact - w.center), wall_w, w.center, w.axis, s.wall_history[slot],
                                     wall, update_history);
      } else if (s.wall_touching[slot]) {
        s.wall_touching[slot] = 0;
        s.wall_history[slot] = {};
      }
    }
    // end discs at axial = -L/2 (slot 1) and +L/2 (slot 2)
    for (int e = 0; e < 2; ++e) {
      const std::size_t slot = base + 1 + e;
      const double sign = e == 0 ? -1.0 : 1.0;
      const double dist = w.half_length - sign * axial;  // from the disc, inwards
      const double delta = ri - dist;
      if (w.caps && delta > 0.0 && r < w.radius) {
        s.wall_touching[slot] = 1;
        const Vec3 en = w.axis * (-sign);
        const Vec3 contact = p.x[i] - en * dist;
        queue_wall_contact<R, Limit>(model, s, sc, acc, i, w.type, en, delta, contact,
                                     cross(wall_w, contact - w.center), wall_w, w.center, w.axis, s.wall_history[slot],
                                     wall, update_history);
      } else if (s.wall_touching[slot]) {
        s.wall_touching[slot] = 0;
        s.wall_history[slot] = {};
      }
    }
  }
}

// Particle i against every mesh wall. Each mesh contact is matched to the particle's contact
// of the previous step on the same mesh with the closest normal direction (cos > 0.5), whose
// history it continues; unmatched old contacts have ended.
//
// A particle whose clearance (MeshClearance) still holds cannot touch any mesh: it is
// skipped. One that touches nothing is given its clearance: the distance to the nearest mesh
// within R_i + max(skin, R_i), less R_i.
template <RollingModel R, bool Limit>
inline void mesh_contacts(const Model& model, State& s, int i, Accumulator& acc, ThreadScratch& sc, int first_wall,
                          bool update_history, double sweep_speed) {
  ParticleStore& p = s.particles;
  MeshClearance& clear = s.mesh_clearance[static_cast<std::size_t>(i)];
  if (clear.gap > 0.0 && norm(p.x[i] - clear.x) + sweep_speed * std::abs(s.time - clear.time) < clear.gap) return;
  MeshContactSlot* slots = &s.mesh_slots[static_cast<std::size_t>(i) * max_mesh_contacts];
  const int old_count = s.mesh_contact_count[i];
  bool used[max_mesh_contacts] = {};
  int count = 0;
  const double ri = p.radius[i];
  for (int m = 0; m < static_cast<int>(model.meshes.size()); ++m) {
    const MeshWall& w = model.meshes[m];
    const MeshPose& pose = s.mesh_poses[m];
    w.query->find_contacts(pose.body_to_world.apply_inverse(p.x[i]), ri, sc.mesh_contacts);
    for (const mesh::MeshContact& c : sc.mesh_contacts) {
      if (count == max_mesh_contacts) {
#pragma omp atomic
        ++s.mesh_contact_overflow;
        break;
      }
      const Vec3 en = pose.body_to_world.apply_to_direction(c.normal);
      const Vec3 contact = pose.body_to_world.apply(c.point);
      int best = -1;
      double best_cos = 0.5;
      for (int q = 0; q < old_count; ++q) {
        if (used[q] || slots[q].mesh != m) continue;
        const double cs = dot(slots[q].normal, en);
        if (cs > best_cos) { best_cos = cs; best = q; }
      }
      MeshContactSlot& fresh = sc.matched[count++];
      fresh.mesh = m;
      fresh.normal = en;
      fresh.history = {};
      if (best >= 0) { used[best] = true; fresh.history = slots[best].history; }
      const Vec3 wall_v = cross(pose.omega, contact - pose.axis_point) + w.motion->velocity;
      wall_contact<R, Limit>(model, p, i, w.type, en, ri - c.distance, contact, wall_v, pose.omega, pose.axis_point,
                             pose.axis, fresh.history, acc, first_wall + m, update_history);
    }
  }
  for (int q = 0; q < count; ++q) slots[q] = sc.matched[q];
  s.mesh_contact_count[i] = static_cast<std::uint8_t>(count);
  clear.gap = -1.0;
  if (count > 0 || !model.neighbor.mesh_clearance) return;
  const double margin = std::max(model.neighbor.skin, ri);
  double gap = margin;
  for (int m = 0; m < static_cast<int>(model.meshes.size()); ++m)
    gap = std::min(gap, model.meshes[m].query->distance_within(s.mesh_poses[m].body_to_world.apply_inverse(p.x[i]), ri + margin) - ri);
  clear = {p.x[i], s.time, gap};
}

// Resets the clearances when the particles or the mesh walls (their queries and motions)
// are not those they were found for.
void check_mesh_clearance(const Model& model, State& s) {
  const auto n = static_cast<std::size_t>(s.particles.size());
  std::vector<const void*>& key = s.mesh_clearance_key;
  bool same = s.mesh_clearance.size() == n && key.size() == 2 * model.meshes.size();
  for (std::size_t m = 0; same && m < model.meshes.size(); ++m)
    same = key[2 * m] == model.meshes[m].query.get() && key[2 * m + 1] == model.meshes[m].motion.get();
  if (same) return;
  s.mesh_clearance.assign(n, MeshClearance{});
  key.clear();
  for (const MeshWall& w : model.meshes) {
    key.push_back(w.query.get());
    key.push_back(w.motion.get());
  }
}

// ---- particle pairs ------------------------------------------------------------------
// The pairs are evaluated in three passes per batch of touching pairs: detection over the
// Verlet list (which entries touch, without a branch on the outcome), a gather of the
// touching pairs' kinematics into a structure of arrays, the SIMD contact law
// (contact/hertz_mindlin_batch.hpp), and a scatter of forces, torques and histories.

// Slots [lo, hi) of the particle arrays belong to one thread: it writes their forces.
struct Range {
  int lo, hi;
  bool owns(int j) const { return j >= lo && j < hi; }
};

// Out of line: inlined into pair_contacts' detection scan, its code would take the scan's
// registers (g++ then reloads the array pointers and x_i from the stack on every entry).
// Single: all particles have one type (NeighborState::single_type), so every lane has the
// same pair constants: they fill the batch once, and the gather skips them. Uniform (with
// Single): they also have one radius and one mass (NeighborState::uniform_radius), which
// likewise fill the batch once.
template <RollingModel R, bool Limit, bool Single, bool Uniform>
[[gnu::noinline]] void flush_batch(const Model& model, State& s, ThreadScratch& sc, int count, const Range& own,
                                   bool update_history) {
  if (count == 0) return;
  ParticleStore& p = s.particles;
  PairList& list = s.pairs;
  contact::PairBatch& b = *sc.batch;
  if constexpr (Uniform) {
    const double r = s.neighbor.uniform_radius, m = s.neighbor.uniform_mass;
    if (!sc.batch_sizes_valid || sc.batch_radius != r || sc.batch_mass != m) {
      for (double* v : {b.ri, b.rj}) std::fill_n(v, contact::batch_capacity, r);
      for (double* v : {b.mi, b.mj}) std::fill_n(v, contact::batch_capacity, m);
      sc.batch_radius = r;
      sc.batch_mass = m;
      sc.batch_sizes_valid = true;
    }
  } else {
    sc.batch_sizes_valid = false;
  }
  if constexpr (Single) {
    const PairConstants& c = model.pairs(s.neighbor.single_type, s.neighbor.single_type);
    const PairConstants& have = sc.batch_constants;
    if (!sc.batch_constants_valid || c.y_star != have.y_star || c.g_star != have.g_star || c.damp_n != have.damp_n ||
        c.damp_t != have.damp_t || c.mu != have.mu || c.mu_r != have.mu_r) {
      std::fill_n(b.y_star, contact::batch_capacity, c.y_star);
      std::fill_n(b.g_star, contact::batch_capacity, c.g_star);
      std::fill_n(b.damp_n, contact::batch_capacity, c.damp_n);
      std::fill_n(b.damp_t, contact::batch_capacity, c.damp_t);
      std::fill_n(b.mu, contact::batch_capacity, c.mu);
      std::fill_n(b.mu_r, contact::batch_capacity, c.mu_r);
      sc.batch_constants = c;
      sc.batch_constants_valid = true;
    }
  } else {
    sc.batch_constants_valid = false;
  }
  for (int a = 0; a < count; ++a) {
    const int k = sc.batch_k[a], i = sc.batch_i[a], j = list.partner[k];
    const Vec3 d = p.x[i] - p.x[j], vr = p.v[i] - p.v[j];
    b.dx[a] = d.x; b.dy[a] = d.y; b.dz[a] = d.z;
    b.vx[a] = vr.x; b.vy[a] = vr.y; b.vz[a] = vr.z;
    b.wix[a] = p.w[i].x; b.wiy[a] = p.w[i].y; b.wiz[a] = p.w[i].z;
    b.wjx[a] = p.w[j].x; b.wjy[a] = p.w[j].y; b.wjz[a] = p.w[j].z;
    if constexpr (!Uniform) {
      b.ri[a] = p.radius[i]; b.rj[a] = p.radius[j];
      b.mi[a] = p.mass[i]; b.mj[a] = p.mass[j];
    }
    if constexpr (!Single) {
      const PairConstants& c = model.pairs(p.type[i], p.type[j]);
      b.y_star[a] = c.y_star; b.g_star[a] = c.g_star; b.damp_n[a] = c.damp_n;
      b.damp_t[a] = c.damp_t; b.mu[a] = c.mu; b.mu_r[a] = c.mu_r;
    }
    const PairHistory& h = list.history[k];
    b.sx[a] = h.shear.x; b.sy[a] = h.shear.y; b.sz[a] = h.shear.z;
    b.rx[a] = h.roll.x; b.ry[a] = h.roll.y; b.rz[a] = h.roll.z;
  }
  // pad to whole SIMD vectors
  const int padded = (count + 7) / 8 * 8;
  pad_batch(b, count, padded);
  contact::hertz_mindlin_batch<R, Limit>(b, padded, model.dt);
  for (int a = 0; a < count; ++a) {
    const int k = sc.batch_k[a], i = sc.batch_i[a], j = list.partner[k];
    list.touching[k] = 1;
    if (update_history) list.history[k] = {{b.sx[a], b.sy[a], b.sz[a]}, {b.rx[a], b.ry[a], b.rz[a]}};
    const Vec3 f{b.fx[a], b.fy[a], b.fz[a]};
    p.f[i] += f;
    p.t[i] += Vec3{b.tix[a], b.tiy[a], b.tiz[a]};
    const Vec3 tj{b.tjx[a], b.tjy[a], b.tjz[a]};
    if (own.owns(j)) {
      p.f[j] -= f;
      p.t[j] += tj;
    } else {
      sc.ghosts.push_back({j, -f, tj});
    }
  }
}

// Every pair owned by the particles of the range. The arrays are read through local
// pointers: the byte-wide stores to `touching` may alias anything, and would otherwise make
// the compiler reload every vector's data pointer and x_i on each list entry. (An AVX-512
// form of this scan, 8 entries at a time with gathered partners and compressed stores, gave
// the same forces to the bit but ran at 0.66x on the flowing sugar bed: the gathers cost
// more than the scalar loads they replace; docs/PERFORMANCE.md.)
template <RollingModel R, bool Limit, bool Single, bool Uniform>
void pair_contacts(const Model& model, State& s, ThreadScratch& sc, const Range& own, bool update_history) {
  PairList& list = s.pairs;
  const Vec3* __restrict x = s.particles.x.data();
  const double* __restrict radius = s.particles.radius.data();
  const int* __restrict offset = list.offset.data();
  const int* __restrict partner = list.partner.data();
  std::uint8_t* __restrict touching = list.touching.data();
  int* __restrict batch_k = sc.batch_k;
  int* __restrict batch_i = sc.batch_i;
  const double uniform_rsum = Uniform ? 2.0 * s.neighbor.uniform_radius : 0.0;  // = R_i + R_j, to the bit
  int count = 0;
  for (int i = own.lo; i < own.hi; ++i) {
    const double xi = x[i].x, yi = x[i].y, zi = x[i].z, ri = Uniform ? 0.0 : radius[i];
    for (int k = offset[i], end = offset[i + 1]; k < end; ++k) {
      const int j = partner[k];
      __builtin_prefetch(&list.history[static_cast<std::size_t>(k)]);
      const double rsum = Uniform ? uniform_rsum : ri + radius[j];
      const double dx = xi - x[j].x, dy = yi - x[j].y, dz = zi - x[j].z;
      // whether the pair touches is as likely as not: no branch on it, only on the rare events
      const unsigned touch = dx * dx + dy * dy + dz * dz < rsum * rsum ? 1u : 0u;
      const unsigned ended = touching[k] & (touch ^ 1u);
      batch_k[count] = k;
      batch_i[count] = i;
      count += static_cast<int>(touch);
      if (ended) [[unlikely]] {  // the contact ended: its history is deleted
        touching[k] = 0;
        list.history[static_cast<std::size_t>(k)] = {};
      }
      if (count == contact::batch_capacity) [[unlikely]] {
        flush_batch<R, Limit, Single, Uniform>(model, s, sc, count, own, update_history);
        count = 0;
      }
    }
  }
  flush_batch<R, Limit, Single, Uniform>(model, s, sc, count, own, update_history);
}

// The estimated work of each particle's slot, as a prefix sum (work[i] = the work of slots
// [0, i)), from the list as built: its list entries (detection), those that touch (gather,
// law, scatter), a wall candidate's wall tests, its integration, in units of one list
// entry's detection: per contact and per particle from the shares of a profile of the dense
// sugar bed on one thread; per wall candidate from the two threads' rates on the flowing
// sugar bed (with the walls through the batched law, 6 ran 1.12x faster than the 18 of the
// scalar walls, 3 no faster than 6; docs/PERFORMANCE.md); a mesh query (scalar) as 18 did.
void estimate_work(const Model& model, State& s) {
  constexpr double per_entry = 1.0, per_contact = 1.6, per_wall_candidate = 6.0, per_particle = 1.7,
                   per_mesh_particle = 18.0;
  const PairList& list = s.pairs;
  const int n = s.particles.size();
  std::vector<double>& work = s.neighbor.work;
  work.assign(static_cast<std::size_t>(n) + 1, 0.0);
  for (int i = 0; i < n; ++i) {
    double w = per_particle;
    for (int k = list.offset[i]; k < list.offset[i + 1]; ++k) w += per_entry + per_contact * list.touching[k];
    work[static_cast<std::size_t>(i) + 1] = w;
  }
  for (int i : s.neighbor.wall_candidates) work[static_cast<std::size_t>(i) + 1] += per_wall_candidate;
  if (!model.meshes.empty())  // the mesh queries: like a wall candidate, for every particle
    for (int i = 0; i < n; ++i) work[static_cast<std::size_t>(i) + 1] += per_mesh_particle;
  for (int i = 0; i < n; ++i) work[static_cast<std::size_t>(i) + 1] += work[static_cast<std::size_t>(i)];
  s.neighbor.work_build = s.neighbor.builds;
}

// Marks the particles within reach of a plane or cylinder wall until the next list build.
void find_wall_candidates(const Model& model, State& s) {
  const ParticleStore& p = s.particles;
  const double reach = model.neighbor.skin;
  std::vector<int>& out = s.neighbor.wall_candidates;
  out.clear();
  const int slots = model.wall_slots();
  for (int i = 0; i < p.size(); ++i) {
    const double ri = p.radius[i] + reach;
    bool near = false;
    for (const PlaneWall& w : model.planes) near = near || dot(p.x[i] - w.point, w.normal) < ri;
    for (const CylinderWall& w : model.cylinders) {
      const Vec3 rel = p.x[i] - w.center;
      const double axial = dot(rel, w.axis);
      const double r = norm(rel - w.axis * axial);
      near = near || r > w.radius - ri || (w.caps && std::abs(axial) > w.half_length - ri);
    }
    if (near) {
      out.push_back(i);
    } else {
      // out of reach since the last build, so not touching: no history to keep
      for (int q = 0; q < slots; ++q) {
        const std::size_t slot = static_cast<std::size_t>(i) * slots + q;
        s.wall_touching[slot] = 0;
        s.wall_history[slot] = {};
      }
    }
  }
  s.neighbor.wall_candidates_build = s.neighbor.builds;
  s.neighbor.wall_candidates_planes = model.planes;
  s.neighbor.wall_candidates_cylinders = model.cylinders;
  s.neighbor.wall_candidates_skin = model.neighbor.skin;
}

// Whether the candidates were found since the last list build for walls of this geometry
// (a drum run switches between models whose walls differ only in their spin).
bool wall_candidates_valid(const Model& model, const NeighborState& nb) {
  if (nb.wall_candidates_build != nb.builds || nb.wall_candidates_skin != model.neighbor.skin ||
      nb.wall_candidates_planes.size() != model.planes.size() ||
      nb.wall_candidates_cylinders.size() != model.cylinders.size())
    return false;
  for (std::size_t q = 0; q < model.planes.size(); ++q) {
    const PlaneWall &a = model.planes[q], &b = nb.wall_candidates_planes[q];
    if (!(a.point == b.point && a.normal == b.normal)) return false;
  }
  for (std::size_t q = 0; q < model.cylinders.size(); ++q) {
    const CylinderWall &a = model.cylinders[q], &b = nb.wall_candidates_cylinders[q];
    if (!(a.center == b.center && a.axis == b.axis && a.radius == b.radius && a.half_length == b.half_length &&
          a.caps == b.caps))
      return false;
  }
  return true;
}

// kick_half_dt > 0: each thread then half-kicks its own particles by it (compute_forces_and_kick).
template <RollingModel R, bool Limit>
void compute_forces_with(const Model& model, State& s, bool update_history, double kick_half_dt) {
  ParticleStore& p = s.particles;
  const int n = p.size();
  const int walls = model.wall_count();
  const int first_mesh_wall = static_cast<int>(model.planes.size() + model.cylinders.size());
  const bool have_meshes = !model.meshes.empty();
  s.mesh_poses.resize(model.meshes.size());
  for (std::size_t m = 0; m < model.meshes.size(); ++m) {
    const mesh::MeshMotion& motion = *model.meshes[m].motion;
    s.mesh_poses[m] = {mesh::body_to_world(motion, s.time), mesh::angular_velocity(motion, s.time),
                       mesh::axis_point_at(motion, s.time), motion.axis};
  }
  double sweep_speed = 0.0;  // of the fastest mesh
  for (const MeshWall& w : model.meshes) sweep_speed = std::max(sweep_speed, w.max_wall_speed);
  if (have_meshes) check_mesh_clearance(model, s);
  const bool have_walls = !model.planes.empty() || !model.cylinders.empty();
  if (have_walls && !wall_candidates_valid(model, s.neighbor)) find_wall_candidates(model, s);
  if (s.neighbor.work_build != s.neighbor.builds || s.neighbor.work.size() != static_cast<std::size_t>(n) + 1)
    estimate_work(model, s);
  const int threads = omp_get_max_threads();
  if (static_cast<int>(s.scratch.size()) < threads) s.scratch.resize(static_cast<std::size_t>(threads));
  s.wall_loads.assign(static_cast<std::size_t>(walls), WallLoad{});
  int used_threads = 1;
#pragma omp parallel if (n > 500)
  {
    const int tid = omp_get_thread_num();
    const int nt = omp_get_num_threads();
    ThreadScratch& sc = s.scratch[static_cast<std::size_t>(tid)];
    const auto [lo, hi] = split_by_work(s.neighbor.work, n, tid, nt);
    const Range own{lo, hi};
    sc.ghosts.clear();
    sc.wall_count = 0;
    sc.walls.assign(static_cast<std::size_t>(walls), WallLoad{});
    Accumulator acc{p.f.data(), p.t.data(), sc.walls.data()};
    for (int i = own.lo; i < own.hi; ++i) {
      p.f[i] = model.gravity * p.mass[i];
      p.t[i] = Vec3{};
    }
    if (s.neighbor.single_type >= 0 && s.neighbor.uniform_radius > 0.0)
      pair_contacts<R, Limit, true, true>(model, s, sc, own, update_history);
    else if (s.neighbor.single_type >= 0)
      pair_contacts<R, Limit, true, false>(model, s, sc, own, update_history);
    else
      pair_contacts<R, Limit, false, false>(model, s, sc, own, update_history);
    if (have_walls) {
      const std::vector<int>& cand = s.neighbor.wall_candidates;
      for (auto c = std::lower_bound(cand.begin(), cand.end(), own.lo); c != cand.end() && *c < own.hi; ++c) {
        plane_contacts<R, Limit>(model, s, sc, *c, acc, update_history);
        cylinder_contacts<R, Limit>(model, s, sc, *c, acc, update_history);
      }
      flush_walls<R, Limit>(model, sc, acc, update_history);  // before the meshes: the same order of sums
    }
    if (have_meshes)
      for (int i = own.lo; i < own.hi; ++i) mesh_contacts<R, Limit>(model, s, i, acc, sc, first_mesh_wall, update_history, sweep_speed);
#pragma omp barrier
    // what the other threads owe to this range, in thread order (deterministic)
    for (int q = 0; q < nt; ++q) {
      if (q == tid) continue;
      for (const GhostLoad& g : s.scratch[static_cast<std::size_t>(q)].ghosts)
        if (own.owns(g.j)) {
          p.f[g.j] += g.f;
          p.t[g.j] += g.t;
        }
    }
    // this range's forces are complete
    if (kick_half_dt > 0.0) verlet_kick_range(p, kick_half_dt, own.lo, own.hi);
    if (tid == 0) used_threads = nt;
  }
  // the walls' loads, summed in thread order (deterministic)
  for (int q = 0; q < used_threads; ++q)
    for (int w = 0; w < walls; ++w) {
      const WallLoad& l = s.scratch[static_cast<std::size_t>(q)].walls[static_cast<std::size_t>(w)];
      WallLoad& total = s.wall_loads[static_cast<std::size_t>(w)];
      total.force += l.force;
      total.torque += l.torque;
      total.axial_torque += l.axial_torque;
    }
}

template <RollingModel R>
void compute_forces_rolling(const Model& model, State& s, bool update_history, double kick_half_dt) {
  if (model.law.limit_force) compute_forces_with<R, true>(model, s, update_history, kick_half_dt);
  else compute_forces_with<R, false>(model, s, update_history, kick_half_dt);
}

void compute_forces_then_kick(const Model& model, State& s, bool update_history, double kick_half_dt) {
  if (s.neighbor.dirty) rebuild_neighbors(model, s);
  switch (model.law.rolling) {
    case RollingModel::none: compute_forces_rolling<RollingModel::none>(model, s, update_history, kick_half_dt); break;
    case RollingModel::cdt: compute_forces_rolling<RollingModel::cdt>(model, s, update_history, kick_half_dt); break;
    case RollingModel::epsd2: compute_forces_rolling<RollingModel::epsd2>(model, s, update_history, kick_half_dt); break;
  }
  s.forces_valid = true;
}

}  // namespace

void compute_forces(const Model& model, State& s, bool update_history) {
  compute_forces_then_kick(model, s, update_history, 0.0);
}

void compute_forces_and_kick(const Model& model, State& s) { compute_forces_then_kick(model, s, true, 0.5 * model.dt); }

}  // namespace grancal
