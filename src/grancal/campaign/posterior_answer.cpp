#include "grancal/campaign/posterior_answer.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <set>

#include "grancal/calibration/identifiability.hpp"
#include "grancal/calibration/posterior.hpp"
#include "grancal/calibration/sequential.hpp"
#include "grancal/calibration/surrogate.hpp"
#include "grancal/campaign/point_source.hpp"
#include "grancal/core/error.hpp"

namespace grancal::campaign {

calibration::SequentialProblem sequential_problem(const CampaignSpec& spec);  // sequential_source.cpp

namespace {

using nlohmann::json;

bool inside(const CampaignSpec& spec, const std::vector<double>& x) {
  for (std::size_t k = 0; k < x.size() && k < spec.parameters.size(); ++k)
    if (x[k] < spec.parameters[k].lo || x[k] > spec.parameters[k].hi) return false;
  return x.size() == spec.parameters.size();
}

double number_or_nan(const json& j, const char* key) { return j.contains(key) && j[key].is_number() ? j[key].get<double>() : NAN; }

}  // namespace

std::string parameter_label(const Parameter& p) {
  const auto dot = p.key.rfind('.');
  const std::string last = dot == std::string::npos ? p.key : p.key.substr(dot + 1);
  if (last == "mu_r") return "rolling friction";
  if (last == "mu") return "sliding friction";
  if (last == "e") return "restitution";
  return p.name;
}

json posterior_answer(const CampaignSpec& spec, const std::vector<RunRecord>& runs) {
  std::vector<RunRecord> used;
  int outside = 0;
  for (const RunRecord& r : runs) {
    if (r.status != "ok") continue;
    if (inside(spec, r.params)) used.push_back(r);
    else ++outside;
  }
  if (used.empty())
    throw Error(fmt::format("no successful run lies inside the campaign's bounds ({} outside): nothing to build the posterior on",
                            outside));
  json notes = json::array();
  if (outside > 0) notes.push_back(fmt::format("{} runs outside the campaign's bounds are left out of the posterior", outside));
  const std::vector<calibration::SimulatedValue> values = simulated_values(used);
  const int observables = static_cast<int>(observable_names().size());
  calibration::RegimeSurrogate surrogate;
  surrogate.fit(values, observables, 11);

  const calibration::SequentialProblem problem = sequential_problem(spec);
  std::vector<calibration::MeasuredValue> meas;
  // an observable that no run reports (runs stored before grancal kept it) cannot enter
  for (const calibration::MeasuredValue& m : problem.measurements) {
    const bool simulated = std::any_of(values.begin(), values.end(), [&](const auto& v) { return v.observable == m.observable; });
    if (simulated) meas.push_back(m);
    else
      notes.push_back(fmt::format("condition {} rpm: no run of this campaign reports the {} (runs stored before grancal "
                                  "kept it): that measurement is left out of the posterior",
                                  m.condition, observable_names()[static_cast<std::size_t>(m.observable)]));
  }
  // a measured value beyond every simulated one at its condition
  for (const calibration::MeasuredValue& m : meas) {
    double lo = INFINITY, hi = -INFINITY;
    for (const calibration::SimulatedValue& v : values)
      if (v.observable == m.observable && v.condition == m.condition) lo = std::min(lo, v.value), hi = std::max(hi, v.value);
    const std::string& name = observable_names()[static_cast<std::size_t>(m.observable)];
    const std::string& u = observable_units()[static_cast<std::size_t>(m.observable)];
    const std::string unit = u.empty() ? u : " " + u;
    if (!(lo <= hi))
      notes.push_back(fmt::format("condition {} rpm: no run simulated it; the surrogate extrapolates the {}", m.condition, name));
    else if (m.value < lo - m.uncertainty || m.value > hi + m.uncertainty) {
      const std::vector<int> screened =
          m.observable == observable_angle ? screened_out_past(spec, used, m.condition, m.value > hi) : std::vector<int>{};
      notes.push_back(
          screened.empty()
              ? fmt::format("condition {} rpm: the measured {} {}{} lies outside what any simulation reached "
                            "({:.2f}-{:.2f}{}); no parameter set in the box may reproduce it",
                            m.condition, name, m.value, unit, lo, hi, unit)
              : fmt::format("condition {} rpm: the measured {} {}{} lies outside what the simulations at this speed reached "
                            "({:.2f}-{:.2f}{}); set(s) {}, screened out past the measured angle at {} rpm, did not run this "
                            "speed and may reach it",
                            m.condition, name, m.value, unit, lo, hi, unit, fmt::join(screened, ", "), *spec.design.screen_rpm));
    }
  }
  calibration::PosteriorOptions po;
  po.names = spec.parameter_names();
  po.bounds = spec.bounds();
  po.grid = spec.answer.region_grid;
  const calibration::Posterior post(surrogate, meas, po);

  calibration::IdentifiabilityInput in;
  for (const Parameter& p : spec.parameters) in.labels.push_back(parameter_label(p));
  in.observable_names = observable_names();
  in.observable_units = observable_units();
  std::set<std::pair<double, int>> measured, candidates;
  std::set<int> measured_observables;
  for (const calibration::MeasuredValue& m : meas) measured.insert({m.condition, m.observable}), measured_observables.insert(m.observable);
  // the curvature (no unit) is suggested only where a condition measured it somewhere: an
  // unmeasured observable is scored against the angles' uncertainty (identifiability.hpp)
  for (const calibration::SimulatedValue& v : values)
    if (!measured.count({v.condition, v.observable}) &&
        (v.observable != observable_curvature || measured_observables.count(observable_curvature)))
      candidates.insert({v.condition, v.observable});
  for (const auto& [c, o] : candidates) in.candidates.push_back({c, o});

  json out;
  out["posterior"] = post.to_json(observable_names());
  out["posterior"]["runs_used"] = used.size();
  out["posterior_surrogate"] = surrogate.describe(spec.parameter_names(), observable_names());
  out["identifiability"] = calibration::identifiability(post, in);
  out["notes"] = notes;
  return out;
}

std::string posterior_table(const CampaignSpec& spec, const json& a) {
  if (!a.contains("posterior")) return "";
  const json& p = a["posterior"];
  std::string out = fmt::format("Posterior over the parameters (prior uniform over the bounds; {} runs)\n",
                                p.value("runs_used", 0));
  out += fmt::format("  {:<12} {:>8} {:>19} {:>19}\n", "parameter", "MAP", "68 %", "95 %");
  for (const Parameter& par : spec.parameters) {
    const json& m = p["marginals"][par.name];
    out += fmt::format("  {:<12} {:>8.4g} {:>9.4g}-{:<9.4g} {:>9.4g}-{:<9.4g}\n", par.name.substr(0, 12),
                       p["map"]["params"][par.name].get<double>(), m["interval_68"][0].get<double>(),
                       m["interval_68"][1].get<double>(), m["interval_95"][0].get<double>(), m["interval_95"][1].get<double>());
  }
  const json& c = p["correlation"]["matrix"];
  for (std::size_t i = 0; i < c.size(); ++i)
    for (std::size_t j = i + 1; j < c.size(); ++j)
      out += fmt::format("  correlation {} / {}: {:.2f}\n", spec.parameters[i].name, spec.parameters[j].name, c[i][j].get<double>());
  out += fmt::format("  95 % credible region: {:.1f} % of the box\n", 100.0 * number_or_nan(p["region_95"], "share_of_box"));
  if (a.contains("posterior_surrogate"))
    for (const auto& [name, o] : a["posterior_surrogate"]["observables"].items()) {
      const json& loo = o["loo"];
      if (loo.value("points", 0) == 0) continue;
      out += fmt::format("  surrogate ({}): leave-one-out rmse {:.2f} deg, within 68 % bars {:.0f} %, within 95 % bars {:.0f} %\n",
                         name, number_or_nan(loo, "rmse"), 100 * number_or_nan(loo, "coverage_68"),
                         100 * number_or_nan(loo, "coverage_95"));
    }
  out += "What the measurements say:\n";
  for (const json& line : a["identifiability"]["lines"]) out += "  " + line.get<std::string>() + "\n";
  return out + "\n";
}

double credibility_of(const std::filesystem::path& out, const std::string& point) {
  const std::filesystem::path file = out / "calibration.json";
  std::ifstream in(file);
  if (!in) throw Error("--credibility: cannot read '" + file.string() + "' (run the campaign first)");
  json doc;
  try {
    doc = json::parse(in);
  } catch (const json::exception& e) {
    throw Error("--credibility: '" + file.string() + "' is not valid JSON: " + e.what());
  }
  return credibility_in(doc, fmt::format("'{}'", file.string()), point);
}

double credibility_in(const json& doc, const std::string& source, const std::string& point) {
  const json* grid = nullptr;
  if (doc.contains("analysis") && doc["analysis"].contains("posterior")) grid = &doc["analysis"]["posterior"]["grid"];
  if (grid == nullptr) throw Error("--credibility: " + source + " holds no posterior (made by an older grancal?)");
  const std::vector<std::string> names = (*grid)["parameters"].get<std::vector<std::string>>();
  std::map<std::string, double> given;
  std::size_t start = 0;
  while (start <= point.size()) {
    const std::size_t end = std::min(point.find(',', start), point.size());
    const std::string item = point.substr(start, end - start);
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos) throw Error("--credibility: expected name=value, got '" + item + "'");
    const std::string name = item.substr(0, eq), text = item.substr(eq + 1);
    if (std::find(names.begin(), names.end(), name) == names.end())
      throw Error(fmt::format("--credibility: unknown parameter '{}' (the campaign's are: {})", name, fmt::join(names, ", ")));
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(text, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != text.size() || !std::isfinite(v))
      throw Error(fmt::format("--credibility: {} = '{}' is not a number", name, text));
    if (!given.emplace(name, v).second) throw Error(fmt::format("--credibility: {} is given twice", name));
    start = end + 1;
  }
  std::vector<double> x;
  for (const std::string& n : names) {
    const auto it = given.find(n);
    if (it == given.end()) throw Error(fmt::format("--credibility: no value for parameter '{}' (give all of: {})", n, fmt::join(names, ", ")));
    x.push_back(it->second);
  }
  try {
    return calibration::credibility_from_grid(*grid, x);
  } catch (const ParameterError& e) {
    throw Error(std::string("--credibility: ") + e.what());
  }
}

}  // namespace grancal::campaign
