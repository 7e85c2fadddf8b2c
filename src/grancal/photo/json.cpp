#include "grancal/photo/json.hpp"

#include <cmath>

#include "grancal/core/constants.hpp"

namespace grancal::photo {

namespace {

nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace

nlohmann::json to_json(const Stat& s) {
  nlohmann::json j = {{"mean", number(s.mean)}, {"std", number(s.std)}, {"stderr", number(s.stderr_mean)}, {"frames", s.frames}};
  if (s.time_series) j["cycles"] = s.cycles;  // video frames: the swings their standard error counts
  return j;
}

nlohmann::json to_json(const FrameResult& r) {
  nlohmann::json j{{"source", r.source}, {"frame", r.frame >= 0 ? nlohmann::json(r.frame) : nlohmann::json(nullptr)}};
  if (!r.measurement) {
    j["status"] = "skipped";
    j["reason"] = r.skipped;
    return j;
  }
  const PhotoMeasurement& m = *r.measurement;
  j["status"] = "ok";
  j["angle_deg"] = m.angle.angle_deg;
  j["chord_angle_deg"] = m.chord_angle_deg;
  j["upper_deg"] = m.angle.upper_deg;
  j["lower_deg"] = m.angle.lower_deg;
  j["middle_deg"] = m.angle.middle_deg;
  j["s_shape_deg"] = m.angle.s_shape_deg;
  j["curvature_normalized"] = m.angle.curvature_normalized;
  j["fill_fraction"] = m.fill_fraction;
  j["high_side"] = m.high_side;
  j["bed"] = to_string(m.lighting);
  j["contrast"] = m.contrast;
  j["drum"] = {{"x_px", m.drum.x}, {"y_px", m.drum.y}, {"r_px", m.drum.r}, {"given", m.drum_given}};
  if (!m.drum_given) j["drum"]["support"] = m.circle_support, j["drum"]["rms_px"] = m.circle_rms_px;
  j["fit"] = {{"u_from_px", m.angle.u_from}, {"u_to_px", m.angle.u_to}, {"points", m.angle.fit.points},
              {"rms_px", m.angle.fit.rms}, {"surface_points", m.surface.u.size()}};
  return j;
}

nlohmann::json to_json(const PhotoSeries& s) {
  nlohmann::json j;
  j["schema_version"] = output_schema_version;  // docs/OUTPUTS.md
  j["angle_deg"] = to_json(s.angle);  // with analyze's keys for upper and lower (docs/OUTPUTS.md)
  j["angle_deg"]["upper"] = number(s.upper.mean);
  j["angle_deg"]["lower"] = number(s.lower.mean);
  j["angle_deg"]["upper_lower_mean"] = number(0.5 * (s.upper.mean + s.lower.mean));
  j["chord_angle_deg"] = to_json(s.chord);
  j["curvature_normalized"] = to_json(s.curvature_normalized);
  j["fill_fraction"] = to_json(s.fill);
  std::size_t skipped = 0;
  int right = 0, left = 0;
  for (const FrameResult& r : s.frames) {
    if (!r.measurement) ++skipped;
    else (r.measurement->high_side == "right" ? right : left)++;
  }
  j["high_side"] = right >= left ? "right" : "left";
  j["frames_total"] = s.frames.size();
  j["frames_skipped"] = skipped;
  for (const FrameResult& r : s.frames) {
    if (r.measurement) {
      j["drum"] = to_json(r)["drum"];
      break;
    }
  }
  j["frames"] = nlohmann::json::array();
  for (const FrameResult& r : s.frames) j["frames"].push_back(to_json(r));
  return j;
}

}  // namespace grancal::photo
