#pragma once
// The case file's sections, each read from its own table (internal to the spec module).
// Readers are called in dependency order: materials first (types are referenced by the
// drum and the particles), then geometry, then the run settings; check_case() last.
#include <filesystem>

#include "grancal/spec/case.hpp"
#include "grancal/spec/toml_reader.hpp"

namespace grancal::spec::detail {

CaseInfo read_info(TableReader& root, const std::string& default_name);
MaterialsSpec read_materials(TableReader& root);
DrumSpec read_drum(TableReader& root, const std::filesystem::path& base_dir, const MaterialsSpec& materials);
ParticlesSpec read_particles(TableReader& root, const MaterialsSpec& materials);
FillSpec read_fill(TableReader& root, const DrumSpec& drum, const ParticlesSpec& particles);
RotationSpec read_rotation(TableReader& root);
TimestepSpec read_timestep(TableReader& root);
SettlingSpec read_settling(TableReader& root);
NeighborSpec read_neighbor(TableReader& root, const ParticlesSpec& particles);
GravitySpec read_gravity(TableReader& root, const DrumSpec& drum);
OutputSpec read_output(TableReader& root);
EarlyStopSpec read_early_stop(TableReader& root);

// Cross-section rules: every type used, every pair that can touch defined, speed below the
// critical speed unless allowed.
void check_materials_used(const CaseSpec& spec);
void check_pairs_complete(const CaseSpec& spec);
void check_speed(const CaseSpec& spec);

// A type name usable in a dotted key (letters, digits, _ and -).
bool is_plain_name(std::string_view name);

}  // namespace grancal::spec::detail
