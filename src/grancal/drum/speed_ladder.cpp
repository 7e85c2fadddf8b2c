#include "grancal/drum/speed_ladder.hpp"

#include <fmt/format.h>
#include <memory>

#include "grancal/core/error.hpp"

namespace grancal::drum {

namespace {

void check_starts(const DrumSetup& setup, std::span<const double> starts) {
  if (starts.size() > setup.stage_rpm.size())
    throw Error(fmt::format("speed ladder: stage {} asked for, the case has {}", starts.size(), setup.stage_rpm.size()));
  for (std::size_t k = 1; k < starts.size(); ++k)
    if (!(starts[k] >= starts[k - 1])) throw Error("speed ladder: stage start times must not decrease");
}

// The rotation of a wall that turns with the drum (angular speed `omega` at stage 0's speed)
// through stages 1 .. starts.size() - 1, each ramped from the one before.
template <typename Motion, typename Continue>
Motion through_stages(const DrumSetup& setup, std::span<const double> starts, Motion m, double omega_0, Continue cont) {
  for (std::size_t k = 1; k < starts.size(); ++k)
    m = cont(m, starts[k], omega_0 * setup.stage_rpm[k] / setup.stage_rpm[0], setup.ramp_time);
  return m;
}

mesh::MeshMotion stage_motion(const DrumSetup& setup, std::span<const double> starts, const mesh::MeshMotion& m) {
  if (m.omega == 0.0) return m;  // a wall that stands still
  return through_stages(setup, starts, m, m.omega, [](const mesh::MeshMotion& at, double t0, double w, double ramp) {
    return mesh::continued(at, t0, w, ramp);
  });
}

Spin stage_spin(const DrumSetup& setup, std::span<const double> starts, const Spin& s) {
  if (s.omega == 0.0) return s;
  return through_stages(setup, starts, s, s.omega, [](const Spin& at, double t0, double w, double ramp) {
    return continued(at, t0, w, ramp);
  });
}

}  // namespace

SceneSpec stage_scene(const DrumSetup& setup, std::span<const double> starts) {
  check_starts(setup, starts);
  SceneSpec scene = setup.scene;
  if (starts.size() <= 1) return scene;
  for (PlaneWall& p : scene.planes) p.spin = stage_spin(setup, starts, p.spin);
  for (CylinderWall& c : scene.cylinders) c.spin = stage_spin(setup, starts, c.spin);
  for (MeshWall& w : scene.meshes) w.motion = std::make_shared<const mesh::MeshMotion>(stage_motion(setup, starts, *w.motion));
  return scene;
}

std::vector<mesh::MeshMotion> stage_display_motions(const DrumSetup& setup, std::span<const double> starts) {
  check_starts(setup, starts);
  std::vector<mesh::MeshMotion> out;
  for (const mesh::MeshMotion& m : setup.display_motions) out.push_back(stage_motion(setup, starts, m));
  return out;
}

}  // namespace grancal::drum
