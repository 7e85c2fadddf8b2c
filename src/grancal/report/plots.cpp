#include "grancal/report/plots.hpp"

#include <algorithm>
#include <cmath>

namespace grancal::report {
namespace {

using nlohmann::json;

const json kConfig = {{"axis", {{"labelFontSize", 12}, {"titleFontSize", 13}, {"titleFontWeight", 500}, {"gridColor", "#e8ecf1"}}},
                      {"legend", {{"labelFontSize", 12}, {"titleFontSize", 12}, {"titleFontWeight", 500}}},
                      {"title", {{"fontSize", 14}, {"fontWeight", 600}, {"anchor", "start"}}},
                      {"view", {{"stroke", nullptr}}},
                      {"font", "system-ui, -apple-system, 'Segoe UI', Roboto, 'DejaVu Sans', sans-serif"}};

json base(double height = 260) {
  return {{"width", "container"}, {"height", height}, {"autosize", {{"type", "fit-x"}, {"contains", "padding"}}},
          {"config", kConfig}, {"layer", json::array()}};
}

json layer(const std::string& name, json values, json mark, json encoding) {
  return {{"name", name}, {"data", {{"values", std::move(values)}}}, {"mark", std::move(mark)}, {"encoding", std::move(encoding)}};
}

constexpr const char* kTimeTitle = "time since the drum started (s)";

json q(const std::string& field, const std::string& title, json extra = json::object()) {
  json e = {{"field", field}, {"type", "quantitative"}, {"title", title}};
  e.update(extra);
  return e;
}

// The time axis spans the data exactly (points would otherwise pad it).
json t_axis(const std::string& field) { return q(field, kTimeTitle, {{"scale", {{"nice", false}, {"padding", 0}, {"zero", false}}}}); }

const json kZoom = json::array({{{"name", "zoom"}, {"select", "interval"}, {"bind", "scales"}}});

json time_values(const std::vector<TimePoint>& pts, const char* key) {
  json v = json::array();
  for (const TimePoint& p : pts)
    if (std::isfinite(p.t) && std::isfinite(p.value)) v.push_back({{"t", p.t}, {key, p.value}});
  return v;
}

void add_window(json& spec, const SteadyWindow& w, const std::string& y_title, bool band, bool shade = true) {
  const json x = t_axis("t0");
  if (shade) spec["layer"].push_back(layer("window", json::array({{{"t0", w.from_s}, {"t1", w.to_s}}}),
                                {{"type", "rect"}, {"color", "#2563eb"}, {"opacity", 0.07}},
                                {{"x", x}, {"x2", {{"field", "t1"}}}}));
  const double lo = w.mean - w.stderr_, hi = w.mean + w.stderr_;
  if (band)
    spec["layer"].push_back(layer("band", json::array({{{"t0", w.from_s}, {"t1", w.to_s}, {"lo", lo}, {"hi", hi}}}),
                                  {{"type", "rect"}, {"color", "#f59e0b"}, {"opacity", 0.45}},
                                  {{"x", x}, {"x2", {{"field", "t1"}}}, {"y", q("lo", y_title)}, {"y2", {{"field", "hi"}}}}));
  spec["layer"].push_back(layer("mean", json::array({{{"t0", w.from_s}, {"t1", w.to_s}, {"mean", w.mean}, {"se", w.stderr_}}}),
                                {{"type", "rule"}, {"color", "#b45309"}, {"strokeWidth", 2}},
                                {{"x", x}, {"x2", {{"field", "t1"}}}, {"y", q("mean", y_title)},
                                 {"tooltip", json::array({q("mean", "steady mean", {{"format", ".4g"}}),
                                                          q("se", "standard error", {{"format", ".3g"}})})}}));
}

// Invisible points over a line: hover values without changing the line.
json hover_layer(const json& values, const std::string& y_field, const std::string& y_title) {
  return layer("hover", values, {{"type", "point"}, {"opacity", 0}, {"size", 60}},
               {{"x", t_axis("t")}, {"y", q(y_field, y_title)},
                {"tooltip", json::array({q("t", "time (s)", {{"format", ".4g"}}), q(y_field, y_title, {{"format", ".4g"}})})}});
}

}  // namespace

json angle_time_plot(const std::vector<TimePoint>& angle, const std::optional<SteadyWindow>& steady, bool is_steady) {
  const std::string y_title = "angle of repose (deg)";
  json spec = base();
  if (steady) add_window(spec, *steady, y_title, true, is_steady);
  const json values = time_values(angle, "angle");
  json line = layer("angle", values, {{"type", "line"}, {"color", "#1d4ed8"}, {"strokeWidth", 1.6}},
                    {{"x", t_axis("t")}, {"y", q("angle", y_title, {{"scale", {{"zero", false}}}})}});
  line["params"] = kZoom;
  spec["layer"].push_back(line);
  spec["layer"].push_back(hover_layer(values, "angle", y_title));
  return spec;
}

json lines_plot(const std::vector<NamedSeries>& series, const std::string& y_title, const std::string& colour_title) {
  json spec = base();
  json values = json::array();
  for (const NamedSeries& s : series)
    for (const TimePoint& p : s.points)
      if (std::isfinite(p.t) && std::isfinite(p.value)) values.push_back({{"t", p.t}, {"value", p.value}, {"series", s.name}});
  const json colour = {{"field", "series"}, {"type", "nominal"}, {"title", colour_title},
                       {"scale", {{"range", {"#1d4ed8", "#dc2626", "#059669", "#9333ea"}}}},
                       {"legend", {{"orient", "top"}, {"direction", "horizontal"}}}};
  json line = layer("series", values, {{"type", "line"}, {"strokeWidth", 1.6}},
                    {{"x", t_axis("t")}, {"y", q("value", y_title, {{"axis", {{"format", ".2~e"}}}})}, {"color", colour}});
  line["params"] = kZoom;
  spec["layer"].push_back(line);
  spec["layer"].push_back(layer("hover", values, {{"type", "point"}, {"opacity", 0}, {"size", 60}},
                                {{"x", t_axis("t")}, {"y", q("value", y_title)},
                                 {"tooltip", json::array({{{"field", "series"}, {"type", "nominal"}, {"title", colour_title}},
                                                          q("t", "time (s)", {{"format", ".4g"}}),
                                                          q("value", y_title, {{"format", ".4g"}})})}}));
  return spec;
}

json torque_plot(const std::vector<TimePoint>& torque, const std::optional<SteadyWindow>& steady_mean, bool is_steady) {
  const std::string y_title = "drive torque (N m)";
  json spec = base();
  if (steady_mean) add_window(spec, *steady_mean, y_title, false, is_steady);
  const json values = time_values(torque, "torque");
  json line = layer("torque", values, {{"type", "line"}, {"color", "#059669"}, {"strokeWidth", 1.4}},
                    {{"x", t_axis("t")}, {"y", q("torque", y_title, {{"axis", {{"format", ".2~e"}}}})}});
  line["params"] = kZoom;
  spec["layer"].push_back(line);
  spec["layer"].push_back(hover_layer(values, "torque", y_title));
  return spec;
}

namespace {

json run_values(const std::vector<RunPoint>& runs, const std::vector<std::string>& names) {
  json v = json::array();
  for (const RunPoint& r : runs) {
    if (!std::isfinite(r.angle)) continue;
    json row = {{"run", r.run}, {"set", r.point}, {"rpm", r.rpm}, {"angle", r.angle}, {"se", r.stderr_}};
    for (std::size_t k = 0; k < names.size() && k < r.params.size(); ++k) row[names[k]] = r.params[k];
    v.push_back(row);
  }
  return v;
}

json run_tooltip(const std::vector<std::string>& names) {
  json t = json::array({{{"field", "run"}, {"type", "ordinal"}, {"title", "run"}}, q("rpm", "speed (rpm)"),
                        q("angle", "angle (deg)", {{"format", ".2f"}}), q("se", "s.e. (deg)", {{"format", ".2f"}})});
  for (const std::string& n : names) t.push_back(q(n, n, {{"format", ".3g"}}));
  return t;
}

constexpr const char* kSpeedTitle = "drum speed (rpm)";
constexpr const char* kAngleTitle = "dynamic angle of repose (deg)";

}  // namespace

json angle_speed_plot(const std::vector<RunPoint>& runs, const std::vector<std::string>& names,
                      const std::vector<Measured>& measured, const std::vector<Predicted>& best_fit,
                      const std::vector<RunPoint>& table7, const std::vector<std::vector<Predicted>>& posterior) {
  json spec = base(330);
  const json x = q("rpm", kSpeedTitle, {{"scale", {{"zero", false}, {"padding", 24}}}});
  const json y = q("angle", kAngleTitle, {{"scale", {{"zero", false}}}});
  json colour = {{"value", "#64748b"}};
  if (!names.empty())
    colour = {{"field", names.front()}, {"type", "quantitative"}, {"title", names.front()}, {"scale", {{"scheme", "viridis"}}}};
  json runs_layer = layer("runs", run_values(runs, names), {{"type", "point"}, {"filled", true}, {"size", 46}, {"opacity", 0.75}},
                          {{"x", x}, {"y", y}, {"color", colour}, {"tooltip", run_tooltip(names)}});
  runs_layer["params"] = kZoom;
  spec["layer"].push_back(runs_layer);
  json post = json::array();
  for (std::size_t s = 0; s < posterior.size(); ++s)
    for (const Predicted& p : posterior[s]) post.push_back({{"sample", s}, {"rpm", p.rpm}, {"angle", p.angle}});
  if (!post.empty())
    spec["layer"].push_back(layer("posterior", post, {{"type", "line"}, {"color", "#9333ea"}, {"opacity", 0.35}, {"strokeWidth", 1}},
                                  {{"x", x}, {"y", y}, {"detail", {{"field", "sample"}, {"type", "nominal"}}}}));
  json best = json::array();
  for (const Predicted& p : best_fit) best.push_back({{"rpm", p.rpm}, {"angle", p.angle}, {"lo", p.angle - p.sd}, {"hi", p.angle + p.sd}});
  if (!best.empty()) {
    spec["layer"].push_back(layer("best_band", best, {{"type", "area"}, {"color", "#dc2626"}, {"opacity", 0.15}},
                                  {{"x", x}, {"y", q("lo", kAngleTitle)}, {"y2", {{"field", "hi"}}}}));
    spec["layer"].push_back(layer("best_fit", best, {{"type", "line"}, {"color", "#dc2626"}, {"strokeWidth", 2}, {"point", false}},
                                  {{"x", x}, {"y", y},
                                   {"tooltip", json::array({q("rpm", kSpeedTitle), q("angle", "best fit (deg)", {{"format", ".2f"}}),
                                                            q("hi", "+1 sd", {{"format", ".2f"}})})}}));
  }
  json t7 = run_values(table7, names);
  if (!t7.empty())
    spec["layer"].push_back(layer("table7", t7, {{"type", "point"}, {"shape", "circle"}, {"filled", false}, {"size", 180},
                                                 {"strokeWidth", 2}, {"color", "#ea580c"}},
                                  {{"x", x}, {"y", y}, {"tooltip", run_tooltip(names)}}));
  json meas = json::array();
  for (const Measured& m : measured)
    meas.push_back({{"rpm", m.rpm}, {"angle", m.angle}, {"lo", m.angle - m.uncertainty}, {"hi", m.angle + m.uncertainty}, {"u", m.uncertainty}});
  if (!meas.empty()) {
    spec["layer"].push_back(layer("measured_error", meas, {{"type", "rule"}, {"color", "#111827"}, {"strokeWidth", 2}},
                                  {{"x", x}, {"y", q("lo", kAngleTitle)}, {"y2", {{"field", "hi"}}}}));
    spec["layer"].push_back(layer("measured", meas, {{"type", "point"}, {"shape", "diamond"}, {"filled", true}, {"size", 110},
                                                     {"color", "#111827"}},
                                  {{"x", x}, {"y", y},
                                   {"tooltip", json::array({q("rpm", kSpeedTitle), q("angle", "measured (deg)", {{"format", ".2f"}}),
                                                            q("u", "uncertainty (deg)", {{"format", ".2f"}})})}}));
  }
  return spec;
}

namespace {

double step_of(const std::vector<double>& axis) {
  if (axis.size() < 2) return 1.0;
  return (axis.back() - axis.front()) / static_cast<double>(axis.size() - 1);
}

json plane_runs(const std::string& a, const std::string& b, const std::vector<RunPoint>& runs) {
  json v = json::array();
  for (const RunPoint& r : runs)
    if (r.params.size() >= 2)
      v.push_back({{"a", r.params[0]}, {"b", r.params[1]}, {"run", r.run}, {"rpm", r.rpm},
                   {"angle", std::isfinite(r.angle) ? json(r.angle) : json(nullptr)}});
  (void)a, (void)b;
  return v;
}

void add_runs_and_best(json& spec, const std::string& a, const std::string& b, const std::vector<RunPoint>& runs,
                       const std::optional<std::vector<double>>& best) {
  const json x = q("a", a), y = q("b", b);
  spec["layer"].push_back(layer("runs", plane_runs(a, b, runs),
                                {{"type", "point"}, {"shape", "circle"}, {"filled", true}, {"size", 40}, {"color", "#ffffff"},
                                 {"stroke", "#111827"}, {"strokeWidth", 1.2}, {"opacity", 1}},
                                {{"x", x}, {"y", y},
                                 {"tooltip", json::array({{{"field", "run"}, {"type", "ordinal"}, {"title", "run"}},
                                                          q("a", a, {{"format", ".3g"}}), q("b", b, {{"format", ".3g"}}),
                                                          q("angle", "simulated angle (deg)", {{"format", ".2f"}})})}}));
  if (best && best->size() >= 2)
    spec["layer"].push_back(layer("best", json::array({{{"a", (*best)[0]}, {"b", (*best)[1]}}}),
                                  {{"type", "point"}, {"shape", "cross"}, {"filled", true}, {"size", 220}, {"color", "#dc2626"},
                                   {"stroke", "#ffffff"}, {"strokeWidth", 1}},
                                  {{"x", x}, {"y", y},
                                   {"tooltip", json::array({q("a", "best " + a, {{"format", ".4g"}}), q("b", "best " + b, {{"format", ".4g"}})})}}));
}

}  // namespace

json plane_map_plot(const PlaneMap& map, const std::vector<RunPoint>& runs, const std::optional<std::vector<double>>& best,
                    const std::string& title) {
  json spec = base(280);
  spec["title"] = title;
  const double da = step_of(map.axis_a), db = step_of(map.axis_b);
  json cells = json::array();
  for (std::size_t i = 0; i < map.axis_a.size(); ++i)
    for (std::size_t j = 0; j < map.axis_b.size(); ++j) {
      const std::size_t k = i * map.axis_b.size() + j;
      if (k >= map.values.size() || !std::isfinite(map.values[k])) continue;
      const double a = map.axis_a[i], b = map.axis_b[j];
      cells.push_back({{"a0", a - da / 2}, {"a1", a + da / 2}, {"b0", b - db / 2}, {"b1", b + db / 2}, {"a", a}, {"b", b},
                       {"v", map.values[k]}});
    }
  json scale = {{"scheme", "viridis"}};
  if (map.diverging) {
    double m = 0;
    for (const json& c : cells) m = std::max(m, std::fabs(c["v"].get<double>()));
    m = std::clamp(m, 1.0, 6.0);  // past 6 sigma the colour says "far off" anyway
    scale = {{"scheme", "redblue"}, {"reverse", true}, {"domain", {-m, m}}, {"clamp", true}};
  }
  spec["layer"].push_back(layer("grid", cells, {{"type", "rect"}},
                                {{"x", q("a0", map.a, {{"scale", {{"nice", false}, {"zero", false}}}})}, {"x2", {{"field", "a1"}}},
                                 {"y", q("b0", map.b, {{"scale", {{"nice", false}, {"zero", false}}}})}, {"y2", {{"field", "b1"}}},
                                 {"color", q("v", map.value_title, {{"scale", scale}, {"legend", {{"orient", "right"}, {"gradientLength", 180}}}})},
                                 {"tooltip", json::array({q("a", map.a, {{"format", ".3g"}}), q("b", map.b, {{"format", ".3g"}}),
                                                          q("v", map.value_title, {{"format", ".3g"}})})}}));
  add_runs_and_best(spec, map.a, map.b, runs, best);
  return spec;
}

json region_plot(const std::string& a, const std::string& b, double cell_a, double cell_b, const std::vector<PlaneRegion>& regions,
                 const std::vector<RunPoint>& runs, const std::optional<std::vector<double>>& best) {
  json spec = base(300);
  const char* colours[] = {"#bfdbfe", "#3b82f6", "#1e3a8a"};
  for (std::size_t r = 0; r < regions.size(); ++r) {
    json cells = json::array();
    for (const auto& c : regions[r].cells)
      if (c.size() >= 2)
        cells.push_back({{"a0", c[0] - cell_a / 2}, {"a1", c[0] + cell_a / 2}, {"b0", c[1] - cell_b / 2}, {"b1", c[1] + cell_b / 2},
                         {"region", regions[r].label}});
    spec["layer"].push_back(layer("region_" + std::to_string(r), cells, {{"type", "rect"}},
                                  {{"x", q("a0", a, {{"scale", {{"nice", false}, {"zero", false}}}})}, {"x2", {{"field", "a1"}}},
                                   {"y", q("b0", b, {{"scale", {{"nice", false}, {"zero", false}}}})}, {"y2", {{"field", "b1"}}},
                                   {"color", {{"field", "region"}, {"type", "nominal"}, {"title", "region"},
                                              {"scale", {{"range", json::array({colours[0], colours[1], colours[2]})}}},
                                              {"legend", {{"orient", "top"}}}}},
                                   {"tooltip", json::array({{{"field", "region"}, {"type", "nominal"}}})}}));
  }
  add_runs_and_best(spec, a, b, runs, best);
  return spec;
}

}  // namespace grancal::report
