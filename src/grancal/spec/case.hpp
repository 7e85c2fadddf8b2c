#pragma once
// The rotating-drum case file, parsed into plain records (pbrt-style parse-then-build).
//
// A case file is TOML; docs/CASE_FILE.md documents every key. load_case() reads it, applies
// `--set key=value` overrides, validates types, ranges and exactly-one-of rules, and returns
// a CaseSpec: plain structs with no engine objects. Values the builder may still reject
// (the timestep, the speed, a mesh file, ...) keep their source location in `where*`
// members, so that a later error can point at file:line:column too.
//
// All quantities are SI (the key names carry the unit: _m, _s, _kg_m3, _pa, ...).
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "grancal/core/error.hpp"
#include "grancal/core/vec3.hpp"

namespace grancal::spec {

// Where a value came from: a SourceLocation (file:line:column, or the text of a `--set`
// override in `file` with line 0). Locations do not take part in record equality: two records
// are equal when their values are, wherever they were written (see the round-trip tests).
struct Where : SourceLocation {
  friend bool operator==(const Where&, const Where&) { return true; }
};

enum class Axis { x, y, z };
enum class WallModel { analytic, mesh };
enum class MaterialKind { particle, wall };
enum class RollingModel { epsd2, cdt, none };
enum class SizeModel { constant, discrete, sieve };
enum class FractionBasis { mass, number };
enum class FillTarget { fill_fraction, bulk_volume, mass, particle_count };
enum class Arrangement { random, segregated_halves };
enum class RunLength { revolutions, duration };
enum class TimestepRule { explicit_dt, rayleigh_fraction };

struct CaseInfo {
  std::string name;
  std::string description;
  std::uint64_t seed = 1;  // random seed for insertion (and anything else random)
  bool operator==(const CaseInfo&) const = default;
};

// One STL wall mesh. Transform order: scale about the origin, then rotate about the origin
// (axis, angle), then translate.
struct MeshSpec {
  std::string name;                 // label for messages and outputs (default: file stem)
  std::filesystem::path file;       // absolute, resolved against the case file's folder
  double scale = 1.0;
  Vec3 rotate_axis{0.0, 0.0, 1.0};  // any non-zero length
  double rotate_angle_deg = 0.0;
  Vec3 translate_m{};
  bool rotates_with_drum = true;    // false: a static wall (e.g. the thesis's front plate)
  std::string material;             // a wall material type
  Where where;                      // the [[drum.mesh]] entry
  Where where_file;
  bool operator==(const MeshSpec&) const = default;
};

struct DrumSpec {
  double inner_diameter_m = 0.0;
  double depth_m = 0.0;  // axial length
  Axis axis = Axis::y;   // the drum axis, through center_m
  Vec3 center_m{};       // the drum spans center +- depth/2 along the axis
  WallModel walls = WallModel::analytic;
  std::string wall_material;  // analytic walls: the material of cylinder and end walls
  bool back_wall_rotates = true;   // analytic: end wall at +depth/2 along the axis
  bool front_wall_rotates = true;  // analytic: end wall at -depth/2 along the axis (the viewed side)
  std::vector<MeshSpec> meshes;    // walls = mesh: at least one
  Where where;
  Where where_inner_diameter;
  Where where_depth;
  double radius_m() const { return 0.5 * inner_diameter_m; }
  double volume_m3() const;  // pi R^2 depth
  bool operator==(const DrumSpec&) const = default;
};

struct MaterialType {
  std::string name;
  MaterialKind kind = MaterialKind::particle;
  double density_kg_m3 = 0.0;  // particles only (walls have infinite mass): 0 for walls
  double youngs_modulus_pa = 0.0;
  double poisson_ratio = 0.0;
  Where where;
  bool operator==(const MaterialType&) const = default;
};

// Contact coefficients of one unordered type pair {a, b} (a.b == b.a).
struct PairSpec {
  std::string a, b;
  double restitution = 0.0;  // e in (0, 1]
  double mu = 0.0;           // sliding (Coulomb) friction
  double mu_r = 0.0;         // rolling friction (unused with rolling_model = none)
  Where where;
  bool operator==(const PairSpec&) const = default;
};

struct MaterialsSpec {
  std::vector<MaterialType> types;  // particle and wall types, sorted by name
  std::vector<PairSpec> pairs;      // every pair that can touch, sorted by (a, b), a <= b
  RollingModel rolling_model = RollingModel::epsd2;
  bool limit_force = false;            // clamp F_n >= 0 (PHYSICS.md; LIGGGHTS default off)
  bool wall_rolling_relative = false;  // wall rolling uses w_i - Omega_wall (default: w_i)
  Where where;
  const MaterialType* find_type(std::string_view name) const;    // nullptr if absent
  const PairSpec* find_pair(std::string_view a, std::string_view b) const;  // symmetric
  bool operator==(const MaterialsSpec&) const = default;
};

// One class of a discrete size distribution: particles of one type and one radius.
struct SizeClass {
  std::string type;  // a particle material type
  double radius_m = 0.0;
  double fraction = 0.0;  // by mass or by number (ParticlesSpec::basis); classes sum to 1
  Where where;
  bool operator==(const SizeClass&) const = default;
};

// Sieve analysis as written: n+1 ascending openings bound n classes.
struct SieveTable {
  std::vector<double> openings_m;
  std::vector<double> retained_mass_fraction;
  bool operator==(const SieveTable&) const = default;
};

struct ParticlesSpec {
  SizeModel size_model = SizeModel::constant;
  FractionBasis basis = FractionBasis::number;  // how classes[i].fraction counts
  std::vector<SizeClass> classes;  // always filled: constant -> 1 class; sieve -> n classes
  SieveTable sieve;                // size_model = sieve only (the table as written)
  Where where;
  double min_radius_m() const;
  double max_radius_m() const;
  bool operator==(const ParticlesSpec&) const = default;
};

struct FillSpec {
  FillTarget target = FillTarget::fill_fraction;
  double fill_fraction = 0.0;    // bulk (settled) volume / drum volume
  double bulk_volume_m3 = 0.0;
  double mass_kg = 0.0;
  std::int64_t particle_count = 0;
  double solid_fraction = 0.6;   // solid volume / bulk volume (fill_fraction, bulk_volume only)
  Arrangement arrangement = Arrangement::random;
  Where where;
  Where where_target;
  bool operator==(const FillSpec&) const = default;
};

struct RotationSpec {
  double speed_rpm = 0.0;  // about +axis, right-handed
  double ramp_up_s = 0.0;  // linear ramp from 0 to speed_rpm (and from each ladder stage to the next)
  // A speed ladder: once the angle at speed_rpm is measured (steady, and its standard error
  // at the early-stop target, or the run length reached), the drum ramps up to each of these
  // in turn over ramp_up_s and the angle is measured again (drum/speed_ladder.hpp).
  // Ascending, above speed_rpm; empty: one speed.
  std::vector<double> step_up_rpm;
  RunLength length = RunLength::duration;  // of each stage of a ladder
  double revolutions = 0.0;
  double duration_s = 0.0;
  bool allow_supercritical = false;  // allow speed above the critical (centrifuging) speed
  // The settled bed is turned rigidly about the drum axis by this angle [deg], in the drum's
  // sense of rotation, before the drum starts (and the turning meshes with it): the bed
  // starts near its angle instead of flat, and the drum need not turn it up to its first
  // avalanche (drum/run.cpp). 0: the bed starts as it settled.
  double start_tilt_deg = 0.0;
  Where where;
  Where where_speed;
  Where where_step_up;
  double omega_rad_s() const;  // 2 pi n / 60
  // Rotation time needed for the run length at speed_rpm (ramp-up included: during the linear
  // ramp the drum turns omega * ramp / 2).
  double run_time_s() const;
  // The same for a stage at `rpm` ramped from `from_rpm` (the stage cap of a ladder).
  double stage_time_s(double rpm, double from_rpm) const;
  // speed_rpm, then step_up_rpm.
  std::vector<double> stage_rpm() const;
  bool operator==(const RotationSpec&) const = default;
};

struct TimestepSpec {
  TimestepRule rule = TimestepRule::explicit_dt;
  double dt_s = 0.0;               // rule = explicit_dt
  double rayleigh_fraction = 0.0;  // rule = rayleigh_fraction: dt = fraction * t_R
  bool force = false;              // override the engine's timestep refusal
  Where where;
  bool operator==(const TimestepSpec&) const = default;
};

struct SettlingSpec {
  double ke_per_particle_j = 0.0;  // settled once mean kinetic energy per particle is below
  double max_time_s = 1.0;         // give up waiting (and go on) after this time
  double stiffness_factor = 0.01;  // Young's moduli times this in the first (soft) stage; 1 = no soft stages
  Where where;
  bool operator==(const SettlingSpec&) const = default;
};

struct NeighborSpec {
  double skin_m = 0.0;  // Verlet skin (default: the smallest particle radius)
  Where where;
  bool operator==(const NeighborSpec&) const = default;
};

struct GravitySpec {
  Vec3 acceleration_m_s2{0.0, 0.0, -9.81};
  Where where;
  bool operator==(const GravitySpec&) const = default;
};

struct OutputSpec {
  double vtk_interval_s = 0.0;     // 0 = no VTK snapshots
  double series_interval_s = 0.01; // time series (energy, torque, ...); 0 = off
  double angle_interval_s = 0.01;  // sampling of the line-fit angle (angle.csv)
  bool images = false;
  bool vtk_ascii = false;          // vtk_format = "ascii"; default "binary" (appended, zlib)
  Where where;
  bool operator==(const OutputSpec&) const = default;
};

struct EarlyStopSpec {
  bool enabled = false;             // [early_stop] present
  double standard_error_deg = 0.0;  // stop once the angle's standard error is below this
  double min_rotation_s = 0.0;      // ... and at least this much rotation has run
  // A speed ladder's later stages (rotation.step_up_rpm): at least this long after each step
  // up; absent: min_rotation_s. The bed is already flowing there, so it settles to the new
  // speed's angle sooner than from rest.
  std::optional<double> min_after_step_s;
  // ... and at least this many complete cycles of the angle's swing in the window
  // (analysis/headline.hpp): a window shorter than a slump of the bed hides its swing
  std::int64_t min_cycles = 4;
  double stage_min_s(std::size_t stage) const { return stage == 0 ? min_rotation_s : min_after_step_s.value_or(min_rotation_s); }
  Where where;
  bool operator==(const EarlyStopSpec&) const = default;
};

struct CaseSpec {
  CaseInfo info;
  DrumSpec drum;
  MaterialsSpec materials;
  ParticlesSpec particles;
  FillSpec fill;
  RotationSpec rotation;
  TimestepSpec timestep;
  SettlingSpec settling;
  NeighborSpec neighbor;
  GravitySpec gravity;
  OutputSpec output;
  EarlyStopSpec early_stop;
  bool operator==(const CaseSpec&) const = default;
};

// Reads and validates a case file. set_overrides are "key=value" strings (dotted keys, e.g.
// "materials.pair.particle.particle.mu=0.75", "drum.mesh[1].scale=0.001"); the value is a
// TOML value (a bare word is taken as a string). Throws grancal::InputError.
CaseSpec load_case(const std::filesystem::path& file, const std::vector<std::string>& set_overrides = {});

// As load_case, from text; source_name is used in messages and its folder resolves mesh paths.
CaseSpec parse_case(std::string_view toml_text, std::string source_name,
                    const std::vector<std::string>& set_overrides = {});

// The effective case as TOML (every key written explicitly, mesh paths absolute), so that
// parse_case(to_toml(c)) == c. Used for the run folder's case.toml record.
std::string to_toml(const CaseSpec& spec);

// Every key (concrete dotted path, e.g. "materials.pair.particle.wall.mu") that this case
// accepts: what `--set` can change. Sorted.
std::vector<std::string> valid_keys(const CaseSpec& spec);

// Names of the enum values as written in case files ("epsd2", "segregated_halves", ...).
std::string_view to_string(Axis v);
std::string_view to_string(RollingModel v);
std::string_view to_string(Arrangement v);
std::string_view to_string(FractionBasis v);

}  // namespace grancal::spec
