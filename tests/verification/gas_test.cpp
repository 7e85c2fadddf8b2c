// An elastic (e = 1, beta = 0: no damping), frictionless (mu = 0) gas of spheres in a closed
// box of six planes, no gravity: velocity Verlet is symplectic, so the total energy
//   E = sum (1/2) m v^2 + (1/2) I w^2 + sum over contacts (8/15) Y* sqrt(R*) delta^(5/2)
// (the Hertz potential, the integral of F_n = (4/3) Y* sqrt(R*) delta^(3/2)) stays within 0.1%
// over 1e5 steps.
#include <gtest/gtest.h>

#include <cmath>

#include "grancal/core/random.hpp"
#include "grancal/sim/step.hpp"
#include "scenes.hpp"

using namespace grancal;
using namespace grancal::verification;

namespace {

constexpr double radius = 5e-3, box = 0.04, speed = 0.5;

double hertz_potential(double y_star, double r_star, double delta) {
  return delta > 0.0 ? 8.0 / 15.0 * y_star * std::sqrt(r_star) * std::pow(delta, 2.5) : 0.0;
}

double total_energy(const Model& model, const State& s) {
  const auto& p = s.particles;
  double e = translational_energy(p) + rotational_energy(p);
  const double ys_pp = model.pairs(0, 0).y_star, ys_pw = model.pairs(0, 1).y_star;
  for (int i = 0; i < p.size(); ++i) {
    for (int j = i + 1; j < p.size(); ++j) {
      const double r_star = p.radius[i] * p.radius[j] / (p.radius[i] + p.radius[j]);
      e += hertz_potential(ys_pp, r_star, p.radius[i] + p.radius[j] - norm(p.x[i] - p.x[j]));
    }
    for (const PlaneWall& w : model.planes)
      e += hertz_potential(ys_pw, p.radius[i], p.radius[i] - dot(p.x[i] - w.point, w.normal));
  }
  return e;
}

}  // namespace

TEST(ElasticGas, TotalEnergyConservedOverOneHundredThousandSteps) {
  const ScopedThreads one_thread(1);
  SceneSpec spec = one_type_scene(soft(), soft_wall(), {1.0, 0.0, 0.0}, RollingModel::none, {}, 0.2 * radius);
  for (int axis = 0; axis < 3; ++axis) {
    Vec3 n{};
    n[axis] = 1.0;
    spec.planes.push_back(PlaneWall{{}, n, 1, {}});
    Vec3 far{};
    far[axis] = box;
    spec.planes.push_back(PlaneWall{far, -n, 1, {}});
  }
  const Model model = compile_with_recommended_dt(spec, radius, 2.0 * speed);
  State s;
  Random rng(7);
  // 2 x 2 x 2 lattice plus 4 more: 12 spheres, random directions at |v| = speed, some spin
  for (int k = 0; k < 12; ++k) {
    const double u = (k % 2 + 0.5) / 2.0, v = ((k / 2) % 2 + 0.5) / 2.0, w = ((k / 4) + 0.5) / 3.0;
    Vec3 dir{rng.normal(), rng.normal(), rng.normal()};
    dir = normalized(dir);
    s.particles.add(0, radius, soft().density, {u * box, v * box, w * box}, dir * speed,
                    {rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0)});
  }
  const double e0 = total_energy(model, s);
  double worst = 0.0;
  std::int64_t contacts_seen = 0;
  for (int block = 0; block < 100; ++block) {
    for (int k = 0; k < 1000; ++k) {
      step(model, s);
      contacts_seen += s.contact_count();
    }
    worst = std::max(worst, std::abs(total_energy(model, s) - e0) / e0);
  }
  EXPECT_EQ(s.step, 100000);
  EXPECT_LT(worst, 1e-3);
  // the gas must actually collide: many contact-steps over the run
  EXPECT_GT(contacts_seen, 10000);
}
