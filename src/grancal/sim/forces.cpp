// Force evaluation: gravity, particle pairs from the Verlet list, primitive walls.
// Threads: each thread owns a static range of particles i and accumulates into its own
// buffer (thread 0 into the particle arrays); the buffers are summed afterwards. Results
// therefore differ between thread counts only by summation order (round-off).
#include <omp.h>

#include "grancal/contact/hertz_mindlin.hpp"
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

template <RollingModel R, bool Limit>
inline void plane_contacts(const Model& model, State& s, int i, Accumulator& acc, bool update_history) {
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
    wall_contact<R, Limit>(model, p, i, w.type, w.normal, delta, contact, wall_v, wall_w, w.point, w.normal,
                           s.wall_history[slot], acc, q, update_history);
  }
}

template <RollingModel R, bool Limit>
inline void cylinder_contacts(const Model& model, State& s, int i, Accumulator& acc, bool update_history) {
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
        wall_contact<R, Limit>(model, p, i, w.type, -out, delta, contact, cross(wall_w, contact - w.center), wall_w,
                               w.center, w.axis, s.wall_history[slot], acc, wall, update_history);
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
        wall_contact<R, Limit>(model, p, i, w.type, en, delta, contact, cross(wall_w, contact - w.center), wall_w,
                               w.center, w.axis, s.wall_history[slot], acc, wall, update_history);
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
template <RollingModel R, bool Limit>
inline void mesh_contacts(const Model& model, State& s, int i, Accumulator& acc, ThreadScratch& sc, int first_wall,
                          bool update_history) {
  ParticleStore& p = s.particles;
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
}

// The pairs owned by particle i (PHYSICS.md contact law, sphere-sphere).
template <RollingModel R, bool Limit>
inline void pair_contacts(const Model& model, State& s, int i, Accumulator& acc, bool update_history) {
  ParticleStore& p = s.particles;
  PairList& list = s.pairs;
  const Vec3 xi = p.x[i], vi = p.v[i], wi = p.w[i];
  const double ri = p.radius[i], mi = p.mass[i];
  const int ti = p.type[i];
  Vec3 fi{}, ti_sum{};
  for (int k = list.offset[i], end = list.offset[i + 1]; k < end; ++k) {
    const int j = list.partner[k];
    const Vec3 dx = xi - p.x[j];
    const double rj = p.radius[j];
    const double rsum = ri + rj;
    const double d2 = norm2(dx);
    if (d2 >= rsum * rsum) {
      if (list.touching[k]) { list.touching[k] = 0; list.history[k] = {}; }
      continue;
    }
    list.touching[k] = 1;
    const double d = std::sqrt(d2);
    const double mj = p.mass[j];
    contact::Kinematics kin;
    kin.en = dx * (1.0 / d);
    kin.delta = rsum - d;
    kin.r_star = ri * rj / rsum;
    kin.m_star = mi * mj / (mi + mj);
    kin.c_i = ri - 0.5 * kin.delta;
    kin.c_j = rj - 0.5 * kin.delta;
    kin.vr = vi - p.v[j];
    kin.w_lever = wi * kin.c_i + p.w[j] * kin.c_j;
    kin.wr = wi - p.w[j];
    PairHistory h = list.history[k];
    const contact::Result r = contact::hertz_mindlin<R, Limit>(model.pairs(ti, p.type[j]), kin, model.dt, h);
    if (update_history) list.history[k] = h;
    fi += r.force_i;
    ti_sum += r.torque_i;
    acc.f[j] -= r.force_i;
    acc.t[j] += r.torque_j;
  }
  acc.f[i] += fi;
  acc.t[i] += ti_sum;
}

template <RollingModel R, bool Limit>
void compute_forces_with(const Model& model, State& s, bool update_history) {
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
  const int threads = omp_get_max_threads();
  if (static_cast<int>(s.scratch.size()) < threads) s.scratch.resize(static_cast<std::size_t>(threads));
  s.wall_loads.assign(static_cast<std::size_t>(walls), WallLoad{});
  const bool have_walls = !model.planes.empty() || !model.cylinders.empty();
#pragma omp parallel if (n > 500)
  {
    const int tid = omp_get_thread_num();
    const int nt = omp_get_num_threads();
    ThreadScratch& sc = s.scratch[static_cast<std::size_t>(tid)];
    Accumulator acc;
    if (tid == 0) {
      acc.f = p.f.data();
      acc.t = p.t.data();
    } else {
      sc.f.resize(static_cast<std::size_t>(n));
      sc.t.resize(static_cast<std::size_t>(n));
      acc.f = sc.f.data();
      acc.t = sc.t.data();
    }
    sc.walls.assign(static_cast<std::size_t>(walls), WallLoad{});
    acc.walls = sc.walls.data();
    std::fill(acc.f, acc.f + n, Vec3{});
    std::fill(acc.t, acc.t + n, Vec3{});
#pragma omp barrier
#pragma omp for schedule(static)
    for (int i = 0; i < n; ++i) {
      pair_contacts<R, Limit>(model, s, i, acc, update_history);
      if (have_walls) {
        plane_contacts<R, Limit>(model, s, i, acc, update_history);
        cylinder_contacts<R, Limit>(model, s, i, acc, update_history);
      }
      if (have_meshes) mesh_contacts<R, Limit>(model, s, i, acc, sc, first_mesh_wall, update_history);
    }
    // implicit barrier: every buffer complete
#pragma omp for schedule(static)
    for (int i = 0; i < n; ++i) {
      Vec3 f = p.f[i], t = p.t[i];
      for (int q = 1; q < nt; ++q) {
        f += s.scratch[static_cast<std::size_t>(q)].f[i];
        t += s.scratch[static_cast<std::size_t>(q)].t[i];
      }
      p.f[i] = f + model.gravity * p.mass[i];
      p.t[i] = t;
    }
#pragma omp single
    for (int q = 0; q < nt; ++q)
      for (int w = 0; w < walls; ++w) {
        const WallLoad& l = s.scratch[static_cast<std::size_t>(q)].walls[static_cast<std::size_t>(w)];
        WallLoad& total = s.wall_loads[static_cast<std::size_t>(w)];
        total.force += l.force;
        total.torque += l.torque;
        total.axial_torque += l.axial_torque;
      }
  }
}

template <RollingModel R>
void compute_forces_rolling(const Model& model, State& s, bool update_history) {
  if (model.law.limit_force) compute_forces_with<R, true>(model, s, update_history);
  else compute_forces_with<R, false>(model, s, update_history);
}

}  // namespace

void compute_forces(const Model& model, State& s, bool update_history) {
  if (s.neighbor.dirty) rebuild_neighbors(model, s);
  switch (model.law.rolling) {
    case RollingModel::none: compute_forces_rolling<RollingModel::none>(model, s, update_history); break;
    case RollingModel::cdt: compute_forces_rolling<RollingModel::cdt>(model, s, update_history); break;
    case RollingModel::epsd2: compute_forces_rolling<RollingModel::epsd2>(model, s, update_history); break;
  }
  s.forces_valid = true;
}

}  // namespace grancal
