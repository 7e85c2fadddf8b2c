#include "grancal/analysis/flow_output.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fmt/format.h>
#include <fstream>
#include <map>
#include <sstream>

#include "grancal/core/atomic_file.hpp"
#include "grancal/core/error.hpp"

namespace grancal::analysis {

namespace {

nlohmann::json number_or_null(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr); }

}  // namespace

std::string direction_name(const Vec3& d) {
  const char* names[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    if (std::abs(std::abs(d[k]) - 1.0) < 1e-9) return std::string(d[k] > 0 ? "+" : "-") + names[k];
  }
  return fmt::format("({:.3f}, {:.3f}, {:.3f})", d.x, d.y, d.z);
}

nlohmann::json measurement_json(const FlowSummary& s, const std::string& high_side) {
  const HeadlineAngle& h = s.headline;
  const RegimeFeatures& f = s.features;
  nlohmann::json j;
  j["angle_deg"] = {{"mean", h.stats.mean},
                    {"std", h.stats.std},
                    {"stderr", h.stats.stderr_mean},
                    {"samples", h.stats.samples},
                    {"block_size", h.stats.block_size},
                    {"cycles", h.stats.cycles},
                    {"upper", number_or_null(s.upper_deg)},
                    {"lower", number_or_null(s.lower_deg)},
                    {"upper_lower_mean", number_or_null(s.upper_lower_mean_deg)}};
  j["window"] = {{"rule", std::string(to_string(h.rule))},
                 {"from_s", h.from_s},
                 {"to_s", h.to_s},
                 {"samples", h.stats.samples},
                 {"note", h.note}};
  j["steady"] = h.steady;
  j["steady_from_s"] = h.steady ? nlohmann::json(h.from_s) : nlohmann::json(nullptr);
  j["samples_total"] = s.samples;
  j["rise_end_s"] = number_or_null(h.rise_end_s);
  j["first_avalanche_s"] = number_or_null(s.first_avalanche_s);
  j["first_avalanche_angle_deg"] = number_or_null(h.first_avalanche_deg);
  j["high_side"] = high_side;
  j["regime"] = std::string(to_string(s.regime));
  j["froude"] = number_or_null(f.froude);
  j["mean_particle_speed_m_s"] = number_or_null(f.snapshot.mean_speed);
  j["features"] = {{"wall_slip", number_or_null(f.snapshot.wall_slip)},
                   {"airborne_share", number_or_null(f.snapshot.airborne_share)},
                   {"carried_over_top_share", number_or_null(f.snapshot.carried_over_top_share)},
                   {"flowing_share", number_or_null(f.snapshot.flowing_share)},
                   {"resting_share", number_or_null(f.resting_share)},
                   {"avalanches", f.series.avalanches},
                   {"avalanche_mean_drop_deg", f.series.avalanche_mean_drop_deg},
                   {"avalanche_period_s", f.series.avalanche_period_s},
                   {"angle_range_deg", f.series.angle_range_deg},
                   {"curvature_normalized", number_or_null(f.curvature_normalized)},
                   {"s_shape_deg", number_or_null(f.s_shape_deg)}};
  return j;
}

std::string headline_line(const FlowSummary& s) {
  const HeadlineAngle& h = s.headline;
  const std::string state = h.rule == WindowRule::insufficient_data ? "INSUFFICIENT DATA"
                            : h.steady                             ? "steady"
                                                                   : "NOT steady";
  return fmt::format("dynamic angle of repose {:.2f} +- {:.2f} deg (line fit; std {:.2f} deg; {} samples from {:.4g} to "
                     "{:.4g} s, {} complete cycle(s) of its swing; {}; window rule {})",
                     h.stats.mean, h.stats.stderr_mean, h.stats.std, h.stats.samples, h.from_s, h.to_s, h.stats.cycles,
                     state, to_string(h.rule));
}

std::string measurement_text(const FlowSummary& s, const std::string& high_side) {
  const RegimeFeatures& f = s.features;
  std::string out = headline_line(s) + "\n";
  out += fmt::format("  window: {}\n", s.headline.note);
  out += fmt::format("  upper {:.2f} deg, lower {:.2f} deg (their mean {:.2f} deg); high side {}\n", s.upper_deg, s.lower_deg,
                     s.upper_lower_mean_deg, high_side);
  out += fmt::format("  regime: {}{}\n", to_string(s.regime),
                     std::isfinite(f.froude) ? fmt::format(" (Froude {:.4g})", f.froude)
                                             : std::string(" (drum speed unknown: no Froude number, wall slip or flowing share; give --rpm)"));
  out += fmt::format("  first avalanche {}; rise ends at {:.4g} s; {} samples in all; mean particle speed {:.4g} m/s\n",
                     std::isfinite(s.first_avalanche_s)
                         ? fmt::format("at t = {:.4g} s from {:.2f} deg", s.first_avalanche_s, s.headline.first_avalanche_deg)
                         : std::string("none"),
                     s.headline.rise_end_s, s.samples, f.snapshot.mean_speed);
  auto share = [](double v, const char* spec) {
    return std::isfinite(v) ? fmt::format(fmt::runtime(spec), v) : std::string("unknown");
  };
  out += fmt::format("  features: wall slip {}, airborne {:.4f}, carried over the top {:.4f}, flowing {} (resting in {} of the "
                     "snapshots), avalanches {} (mean drop {:.2f} deg), curvature kR {:.3f}, S-shape {:.2f} deg\n",
                     share(f.snapshot.wall_slip, "{:.3f}"), f.snapshot.airborne_share, f.snapshot.carried_over_top_share,
                     share(f.snapshot.flowing_share, "{:.3f}"), share(100 * f.resting_share, "{:.0f}%"), f.series.avalanches,
                     f.series.avalanche_mean_drop_deg, f.curvature_normalized, f.s_shape_deg);
  return out;
}

namespace {

// Column name -> accessor of one FlowSample field (as double).
struct Column {
  const char* name;
  double FlowSample::*top = nullptr;
  double AngleMeasurement::*angle = nullptr;
  double SnapshotFeatures::*feature = nullptr;
};

const std::vector<Column>& columns() {
  static const std::vector<Column> c = {
      {"time_s", &FlowSample::time},
      {"angle_deg", nullptr, &AngleMeasurement::angle_deg},
      {"upper_deg", nullptr, &AngleMeasurement::upper_deg},
      {"lower_deg", nullptr, &AngleMeasurement::lower_deg},
      {"middle_deg", nullptr, &AngleMeasurement::middle_deg},
      {"upper_lower_mean_deg", nullptr, &AngleMeasurement::upper_lower_mean_deg},
      {"s_shape_deg", nullptr, &AngleMeasurement::s_shape_deg},
      {"curvature_per_m", nullptr, &AngleMeasurement::curvature},
      {"curvature_normalized", nullptr, &AngleMeasurement::curvature_normalized},
      {"fit_intercept_m", nullptr, nullptr},
      {"fit_slope", nullptr, nullptr},
      {"fit_rms_m", nullptr, nullptr},
      {"fit_points", nullptr, nullptr},
      {"fit_u_from_m", nullptr, &AngleMeasurement::u_from},
      {"fit_u_to_m", nullptr, &AngleMeasurement::u_to},
      {"high_side", nullptr, nullptr},
      {"wall_slip", nullptr, nullptr, &SnapshotFeatures::wall_slip},
      {"airborne_share", nullptr, nullptr, &SnapshotFeatures::airborne_share},
      {"carried_over_top_share", nullptr, nullptr, &SnapshotFeatures::carried_over_top_share},
      {"flowing_share", nullptr, nullptr, &SnapshotFeatures::flowing_share},
      {"mean_speed_m_s", nullptr, nullptr, &SnapshotFeatures::mean_speed},
      {"rotation_sense", nullptr, nullptr, nullptr},
  };
  return c;
}

double get(const FlowSample& s, const Column& c) {
  if (c.top) return s.*c.top;
  if (c.angle) return s.angle.*c.angle;
  if (c.feature) return s.features.*c.feature;
  const std::string n = c.name;
  if (n == "fit_intercept_m") return s.angle.fit.intercept;
  if (n == "fit_slope") return s.angle.fit.slope;
  if (n == "fit_rms_m") return s.angle.fit.rms;
  if (n == "fit_points") return static_cast<double>(s.angle.fit.points);
  if (n == "high_side") return s.angle.high_side;
  return s.features.rotation_sense;  // rotation_sense
}

void set(FlowSample& s, const Column& c, double v) {
  if (c.top) s.*c.top = v;
  else if (c.angle) s.angle.*c.angle = v;
  else if (c.feature) s.features.*c.feature = v;
  else {
    const std::string n = c.name;
    if (n == "fit_intercept_m") s.angle.fit.intercept = v;
    else if (n == "fit_slope") s.angle.fit.slope = v;
    else if (n == "fit_rms_m") s.angle.fit.rms = v;
    else if (n == "fit_points") s.angle.fit.points = static_cast<std::size_t>(std::max(0.0, v));
    else if (n == "high_side") s.angle.high_side = v > 0 ? 1 : -1;
    else s.features.rotation_sense = v > 0 ? 1 : (v < 0 ? -1 : 0);
  }
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, ',')) out.push_back(field);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

}  // namespace

void write_flow_series(const std::filesystem::path& path, std::span<const FlowSample> samples) {
  write_file_atomically(path, [&](std::ostream& out) {
    const auto& cols = columns();
    for (std::size_t k = 0; k < cols.size(); ++k) out << (k ? "," : "") << cols[k].name;
    out << '\n';
    for (const FlowSample& s : samples) {
      for (std::size_t k = 0; k < cols.size(); ++k) out << (k ? "," : "") << fmt::format("{}", get(s, cols[k]));
      out << '\n';
    }
  });
}

std::vector<FlowSample> read_flow_series(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw Error("cannot read the angle series '" + path.string() + "'");
  std::string line;
  int line_no = 1;
  if (!std::getline(in, line)) throw InputError({path.string(), 1, 0}, "empty file: expected the angle series' header line");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  const std::vector<std::string> header = split(line);
  const auto& cols = columns();
  std::vector<int> where(cols.size(), -1);
  for (std::size_t k = 0; k < cols.size(); ++k) {
    for (std::size_t h = 0; h < header.size(); ++h)
      if (header[h] == cols[k].name) where[k] = static_cast<int>(h);
    if (where[k] < 0)
      throw InputError({path.string(), 1, 0},
                       fmt::format("no column '{}': expected the header of a grancal angle series (angle.csv of a run folder, "
                                   "or analyze --series)",
                                   cols[k].name));
  }
  std::vector<FlowSample> samples;
  while (std::getline(in, line)) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    const std::vector<std::string> fields = split(line);
    if (fields.size() != header.size())
      throw InputError({path.string(), line_no, 0}, fmt::format("{} fields, expected {}", fields.size(), header.size()));
    FlowSample s;
    for (std::size_t k = 0; k < cols.size(); ++k) {
      const std::string& text = fields[static_cast<std::size_t>(where[k])];
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(text.c_str(), &end);
      if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE)
        throw InputError({path.string(), line_no, where[k] + 1},
                         fmt::format("'{}' in column {} is not a number", text, cols[k].name));
      set(s, cols[k], v);
    }
    if (!std::isfinite(s.time) || !std::isfinite(s.angle.angle_deg))
      throw InputError({path.string(), line_no, 0}, "time_s and angle_deg must be finite");
    if (!samples.empty() && s.time < samples.back().time)
      throw InputError({path.string(), line_no, 0},
                       fmt::format("time {} s comes before the previous row's {} s", s.time, samples.back().time));
    samples.push_back(s);
  }
  return samples;
}

}  // namespace grancal::analysis
