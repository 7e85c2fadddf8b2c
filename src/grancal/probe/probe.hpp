#pragma once
// The contact-law probe (MercuryDPM-style): shoots one sphere at a plane and two spheres at
// each other with the engine itself, and reports what the material pair does: contact
// duration, peak overlap and force, restitution, Rayleigh time, recommended timestep.
#include "grancal/model/contact_law.hpp"
#include "grancal/model/material.hpp"
#include "grancal/model/timestep.hpp"

namespace grancal {

struct ProbeInput {
  Material particle{"particle", 1570.0, 4.5e8, 0.252, false};  // the seed thesis's sugar (DATA.md)
  Material wall{"wall", 0.0, 4.5e8, 0.252, true};             // walls with the particles' properties
  double radius = 0.53e-3;
  PairCoefficients pair{0.16, 0.5, 1.0};
  double impact_speed = 0.5;
  ContactLaw law{};
  int steps_per_contact = 2000;  // resolution of the probe's own integration
};

struct ImpactResult {
  double contact_time = 0.0;   // time with overlap > 0 [s]
  double peak_overlap = 0.0;   // [m]
  double peak_force = 0.0;     // largest normal force [N]
  double restitution = 0.0;    // separation speed / approach speed
  double dt = 0.0;             // the probe's timestep
  double momentum_error = 0.0; // |p_after - p_before| / |p_before| (sphere-sphere only)
};

struct ProbeReport {
  ProbeInput input;
  ImpactResult wall;           // sphere on plane
  ImpactResult sphere;         // head-on, equal spheres, relative speed = impact_speed
  double hertz_contact_time_wall = 0.0;  // 2.87 (m*^2/(R* Y*^2 u))^(1/5)
  double hertz_peak_overlap_wall = 0.0;  // (15 m* u^2 / (16 Y* sqrt(R*)))^(2/5)
  double rayleigh_time = 0.0;
  double recommended_dt = 0.0;
};

// Head-on impact of a sphere of radius r_i (mass from density) on a plane, or on a second
// sphere (r_j, moving against it). No gravity. Runs the engine until the contact ends.
ImpactResult probe_wall_impact(const ProbeInput& in);
ImpactResult probe_sphere_impact(const ProbeInput& in, double radius_j, double density_j, double speed_i, double speed_j);

ProbeReport run_probe(const ProbeInput& in);

}  // namespace grancal
