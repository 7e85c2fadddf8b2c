#pragma once
// The drum's speed ladder (case key rotation.step_up_rpm): one rotation that measures the
// angle at several speeds, lowest first, so that a parameter set's speeds share one fill and
// one start-up. Stage 0 turns the drum up from rest to rotation.speed_rpm over ramp_up_s.
// Stage k > 0 starts when the run ends stage k - 1 (its angle steady and measured to the
// early-stop target, or the stage's run length reached) and ramps linearly from that speed to
// its own over ramp_up_s, continuing every turning wall's angle and angular speed
// (mesh::continued, model/walls.hpp continued), so no wall jumps at a step.
#include <span>
#include <vector>

#include "grancal/drum/setup.hpp"
#include "grancal/mesh/motion.hpp"
#include "grancal/model/model.hpp"

namespace grancal::drum {

// The scene of the stage whose start times (rotation clock, stage 0's is 0) are `starts`:
// stage starts.size() - 1 (empty: stage 0). Throws grancal::Error for more starts than the
// setup has stages or start times that decrease.
SceneSpec stage_scene(const DrumSetup& setup, std::span<const double> starts);
// The display meshes' motions (DrumSetup::display_motions) in that stage.
std::vector<mesh::MeshMotion> stage_display_motions(const DrumSetup& setup, std::span<const double> starts);

}  // namespace grancal::drum
