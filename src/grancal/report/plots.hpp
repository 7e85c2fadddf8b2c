#pragma once
// The plots of the report pages as data: each function returns a Vega-Lite specification
// (JSON, its data inline) that the page hands to vega-embed. Each layer has a name, so the
// rendered marks can be found and counted (SVG class "<name>_marks"): the browser test does.
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace grancal::report {

struct TimePoint {
  double t, value;
};

// The steady window of a run and the angle's mean and standard error over it.
struct SteadyWindow {
  double from_s, to_s, mean, stderr_;
};

// Angle against time: the series (layer "angle"), the steady window ("window", shaded only
// when the run became steady), the mean ("mean") and the mean +- s.e. band ("band").
nlohmann::json angle_time_plot(const std::vector<TimePoint>& angle, const std::optional<SteadyWindow>& steady, bool is_steady);

// One line per named series against time (layer "series"), e.g. kinetic energy parts.
struct NamedSeries {
  std::string name;
  std::vector<TimePoint> points;
};
nlohmann::json lines_plot(const std::vector<NamedSeries>& series, const std::string& y_title, const std::string& colour_title);

// Drive torque against time (layer "torque") and its steady mean ("mean").
nlohmann::json torque_plot(const std::vector<TimePoint>& torque, const std::optional<SteadyWindow>& steady_mean, bool is_steady);

// A campaign's runs for the angle-against-speed plot.
struct RunPoint {
  int run = 0, point = 0;
  double rpm = 0, angle = 0, stderr_ = 0;
  std::vector<double> params;
};
struct Measured {
  double rpm, angle, uncertainty;
};
struct Predicted {
  double rpm, angle, sd;
};

// Angle against speed: the runs ("runs"), the measurements ("measured", error bars
// "measured_error"), the best single fit with its surrogate band ("best_fit", "best_band"),
// the per-speed best runs of Table 7 ("table7") and posterior sample curves ("posterior").
nlohmann::json angle_speed_plot(const std::vector<RunPoint>& runs, const std::vector<std::string>& names,
                                const std::vector<Measured>& measured, const std::vector<Predicted>& best_fit,
                                const std::vector<RunPoint>& table7, const std::vector<std::vector<Predicted>>& posterior);

// A quantity over the plane of two parameters: cells ("grid") on axes a and b (values in
// row-major order, a slowest), the runs ("runs") and the best fit ("best").
struct PlaneMap {
  std::string a, b;                // parameter names (x, y)
  std::vector<double> axis_a, axis_b;
  std::vector<double> values;      // axis_a.size() * axis_b.size(); NaN leaves a cell empty
  std::string value_title;         // colour legend title, with unit
  bool diverging = false;          // signed quantity centred on 0 (misfit)
};
nlohmann::json plane_map_plot(const PlaneMap& map, const std::vector<RunPoint>& runs, const std::optional<std::vector<double>>& best,
                              const std::string& title);

// Regions in the plane: each named set of cells ("region_<k>", drawn in order), the runs and the best fit.
struct PlaneRegion {
  std::string label;
  std::vector<std::vector<double>> cells;  // cell centres (a, b)
};
nlohmann::json region_plot(const std::string& a, const std::string& b, double cell_a, double cell_b,
                           const std::vector<PlaneRegion>& regions, const std::vector<RunPoint>& runs,
                           const std::optional<std::vector<double>>& best);

}  // namespace grancal::report
