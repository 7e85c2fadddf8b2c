#pragma once
// Builds the engine model of a rotating-drum experiment from its case file records
// (spec::CaseSpec): materials and pairs, the drum's walls (analytic cylinder and end walls,
// or STL meshes), the particle size classes, the particle count from the fill target, the
// timestep, and the checks that refuse a bad case before any simulation work.
#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "grancal/mesh/motion.hpp"
#include "grancal/mesh/triangle_mesh.hpp"
#include "grancal/model/model.hpp"
#include "grancal/model/timestep.hpp"
#include "grancal/sim/state.hpp"
#include "grancal/spec/case.hpp"

namespace grancal::drum {

struct ParticleClass {
  int type = 0;
  double radius = 0.0;
  double density = 0.0;
  double number_fraction = 0.0;
};

struct DrumSetup {
  spec::CaseSpec spec;
  SceneSpec scene;                 // walls at rest; rotating_model() sets them turning
  std::vector<std::string> type_names;
  std::vector<ParticleClass> classes;
  std::int64_t particle_count = 0;  // placed; for a fill fraction or bulk volume target, overfilled
  // Fill fraction and bulk volume targets are met by levelling: the drum is overfilled by
  // overfill_factor, settled, and the particles above the target level are removed.
  bool level_to_target = false;
  double target_fill_fraction = 0.0;
  static constexpr double overfill_factor = 1.3;
  Vec3 center, axis, gravity;
  double drum_radius = 0.0, drum_depth = 0.0;
  double omega = 0.0;              // [rad/s] at rotation.speed_rpm (the first stage)
  double ramp_time = 0.0;
  // [rad] about +axis (the drum's sense of rotation): the settled bed is turned by it before
  // the drum starts, and the turning meshes start at it (rotation.start_tilt_deg)
  double start_tilt = 0.0;
  double rotation_time = 0.0;      // rotating phase length [s]: at most, the stage caps' sum
  // The speed ladder (drum/speed_ladder.hpp): rotation.speed_rpm then rotation.step_up_rpm,
  // and each stage's longest rotation (its run length, its ramp included). One entry: one speed.
  std::vector<double> stage_rpm;
  std::vector<double> stage_cap_s;
  double critical_rpm = 0.0;       // 60/(2 pi) sqrt(g / R), thesis eq. 31
  double froude = 0.0;             // w^2 R / g
  TimestepReport timestep;
  std::vector<int> rotating_walls; // wall-load indices of the walls that turn with the drum
  std::vector<std::string> wall_names;  // per wall-load index
  std::vector<mesh::TriangleMesh> display_meshes;  // the walls at t = 0, for VTK output
  // Mesh walls: the largest of the turning meshes' median kinks between neighbouring side
  // facets (360/N deg for an N-gon drum, mesh/facet_kinks.hpp); NaN for analytic walls or a
  // side without kinks.
  double wall_facet_deg = NAN;
  std::vector<mesh::MeshMotion> display_motions;   // per display mesh: its motion (rotation clock)
};

// What one case may ask for (docs/CLI.md, "Limits"). A case past max_particles, max_steps
// or the output counts is a typo more often than a plan, and would run for days or fill the
// disk: it is refused unless `force` (grancal run --force). A case whose estimated memory
// exceeds the machine's is refused even when forced.
struct Limits {
  std::int64_t max_particles = 10'000'000;
  double max_steps = 1e8;            // settling (its max_time_s) and rotation together
  double max_vtk_frames = 1e5;
  double max_samples = 1e7;          // series rows and angle samples, each
  bool force = false;
};
// Estimated bytes a run of n particles holds (particle arrays, pair list with histories,
// wall and mesh histories, neighbour grid, the copies made for outputs): 2 kB a particle.
std::uint64_t estimated_run_bytes(std::int64_t particles);
// Physical memory of this machine (or the cgroup's limit, if lower), bytes.
std::uint64_t machine_memory_bytes();

// Throws grancal::InputError (file:line of the offending key) or ParameterError.
DrumSetup make_setup(const spec::CaseSpec& spec, const Limits& limits = {});
// The model with the drum at rest (filling, settling) and turning (time 0 = rotation start).
// softening < 1 scales every Young's modulus by it and the step by 1/sqrt(softening) (the
// settling's soft stages, drum/run.cpp): the same dt over the Rayleigh time, fewer steps.
Model resting_model(const DrumSetup& setup, double softening = 1.0);
Model rotating_model(const DrumSetup& setup);
// The turning model of a speed-ladder stage (stage_scene of drum/speed_ladder.hpp).
Model rotating_model(const DrumSetup& setup, std::span<const double> stage_starts);

// Drum torque about its axis from the wall loads of the turning walls: the torque the drive
// must supply to keep the speed (minus the bed's torque on the walls).
double drive_torque(const DrumSetup& setup, const std::vector<WallLoad>& loads);

}  // namespace grancal::drum
