#include "grancal/campaign/report.hpp"

#include <fmt/format.h>

#include <cmath>

#include "grancal/calibration/answer.hpp"
#include "grancal/campaign/posterior_answer.hpp"
#include "grancal/core/atomic_file.hpp"
#include "grancal/core/constants.hpp"
#include "grancal/core/error.hpp"

namespace grancal::campaign {
namespace {

std::string csv_text(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

double number_or_nan(const nlohmann::json& j, const char* key) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : std::nan("");
}

std::string params_text(const CampaignSpec& spec, const nlohmann::json& params) {
  std::string out;
  for (std::size_t i = 0; i < spec.parameters.size(); ++i) {
    double v = std::nan("");
    if (params.is_array() && i < params.size()) v = params[i].get<double>();
    else if (params.is_object() && params.contains(spec.parameters[i].name)) v = params[spec.parameters[i].name].get<double>();
    out += fmt::format(" {:>10.4g}", v);
  }
  return out;
}

std::string params_header(const CampaignSpec& spec) {
  std::string out;
  for (const Parameter& p : spec.parameters) out += fmt::format(" {:>10}", p.name.substr(0, 10));
  return out;
}

std::string table7(const CampaignSpec& spec, const nlohmann::json& rows) {
  std::string out = "Per-condition best fits (thesis Table 7 layout: the simulated run closest to each measurement)\n";
  out += fmt::format("{:>8} {:>9} {:>5}{} {:>10}\n", "rpm", "measured", "run", params_header(spec), "simulated");
  for (const nlohmann::json& r : rows)
    out += fmt::format("{:>8.4g} {:>9.2f} {:>5}{} {:>10.2f}\n", number_or_nan(r, "condition"), number_or_nan(r, "measured"),
                       r.value("run", 0), params_text(spec, r.value("params", nlohmann::json())), number_or_nan(r, "simulated"));
  return out;
}

std::string best_overall(const CampaignSpec& spec, const nlohmann::json& best) {
  std::string out = "\nBest single parameter set over all conditions (surrogate minimiser of sum w ((pred - meas)/u)^2)\n";
  out += fmt::format("{}\n{} objective {:.4g}\n", params_header(spec), params_text(spec, best.value("params", nlohmann::json())),
                     number_or_nan(best, "objective"));
  out += fmt::format("{:>8} {:>9} {:>6} {:>10} {:>8} {:>7}\n", "rpm", "measured", "u", "predicted", "pred sd", "agrees");
  for (const nlohmann::json& c : best.value("per_condition", nlohmann::json::array()))
    out += fmt::format("{:>8.4g} {:>9.2f} {:>6.2f} {:>10.2f} {:>8.2f} {:>7}\n", number_or_nan(c, "condition"),
                       number_or_nan(c, "measured"), number_or_nan(c, "uncertainty"), number_or_nan(c, "predicted"),
                       number_or_nan(c, "predicted_sd"), c.value("within_uncertainty", false) ? "yes" : "no");
  return out;
}

std::string region(const nlohmann::json& reg) {
  std::string out = fmt::format("\nAcceptable region of the single-GP surrogate (agreement within {} sigma at every speed; "
                                "kept for comparison, the posterior above is the answer): {} of the grid ({:.1f}%)\n",
                                number_or_nan(reg, "coverage_sigma"), reg.value("count", 0), 100.0 * number_or_nan(reg, "fraction"));
  if (!reg.contains("ranges") || !reg["ranges"].is_object()) return out;
  const nlohmann::json& ranges = reg["ranges"];
  for (auto it = ranges.begin(); it != ranges.end(); ++it)
    if (it->is_array() && it->size() == 2)
      out += fmt::format("  {:<12} {:.4g} .. {:.4g}\n", it.key(), (*it)[0].get<double>(), (*it)[1].get<double>());
  return out;
}

}  // namespace

std::string runs_csv(const CampaignSpec& spec, const std::vector<RunRecord>& runs) {
  std::string out = "run,point,rpm";
  for (const Parameter& p : spec.parameters) {
    out += ',';
    out += csv_text(p.name);
  }
  out += ",status,angle_mean,angle_std,angle_stderr,angle_upper,angle_lower,angle_samples,regime,steady_from_s,wall_s,"
         "simulated_s,particles,lost_particles,bed_reused,grancal_version,message\n";
  for (const RunRecord& r : runs) {
    out += fmt::format("{},{},{}", r.run, r.point, r.rpm);
    for (double v : r.params) out += fmt::format(",{}", v);
    out += fmt::format(",{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n", r.status, r.angle.mean, r.angle.std, r.angle.stderr_,
                       r.angle.upper, r.angle.lower, r.angle.samples, csv_text(r.regime),
                       std::isfinite(r.steady_from_s) ? fmt::format("{}", r.steady_from_s) : std::string(), r.wall_s,
                       r.simulated_s, r.particles, r.lost_particles, r.bed_reused ? 1 : 0, csv_text(r.grancal_version),
                       csv_text(r.message));
  }
  return out;
}

nlohmann::json analyse_campaign(const CampaignSpec& spec, const std::vector<RunRecord>& runs) {
  std::vector<calibration::Observation> obs;
  for (const RunRecord& r : runs)
    if (r.status == "ok") obs.push_back({r.params, r.rpm, r.angle.mean, r.angle.stderr_, r.point});
  if (obs.empty()) throw Error("no run of the campaign succeeded: nothing to analyse");
  std::vector<calibration::Measurement> meas;
  calibration::AnswerOptions opt;
  for (const Condition& c : spec.conditions) {
    meas.push_back({c.rpm, c.angle_deg, c.uncertainty_deg.value_or(1.0)});
    opt.weights.push_back(c.weight);
  }
  opt.coverage_sigma = spec.answer.coverage_sigma;
  opt.region_grid = spec.answer.region_grid;
  opt.parameter_names = spec.parameter_names();
  opt.bounds = spec.bounds();
  nlohmann::json answer = calibration::analyse(obs, meas, opt);
  nlohmann::json post = posterior_answer(spec, runs);
  for (const char* key : {"posterior", "posterior_surrogate", "identifiability"}) answer[key] = post[key];
  for (const nlohmann::json& n : post["notes"]) answer["notes"].push_back(n);
  return answer;
}

std::string answer_table(const CampaignSpec& spec, const nlohmann::json& a) {
  std::string out = posterior_table(spec, a);
  out += table7(spec, a.value("per_condition_best", nlohmann::json::array()));
  if (a.contains("best_overall")) out += best_overall(spec, a["best_overall"]);
  if (a.contains("acceptable_region") && spec.answer.acceptable_region) out += region(a["acceptable_region"]);
  for (const nlohmann::json& n : a.value("notes", nlohmann::json::array()))
    if (n.is_string()) out += "note: " + n.get<std::string>() + "\n";
  return out;
}

nlohmann::json answer_document(const CampaignSpec& spec, const std::vector<RunRecord>& runs) {
  nlohmann::json doc;
  doc["schema_version"] = output_schema_version;  // docs/OUTPUTS.md
  doc["campaign"] = {{"name", spec.name}, {"file", spec.file.string()}, {"design", to_string(spec.design.kind)},
                     {"parameters", spec.parameter_names()}, {"runs", runs.size()}, {"grancal_version", GRANCAL_VERSION}};
  for (const Parameter& p : spec.parameters)
    doc["campaign"]["parameter_keys"][p.name] = p.key;
  for (const Condition& c : spec.conditions) {  // which photos gave which measured angle
    if (!c.photos) continue;
    doc["campaign"]["photo_conditions"].push_back(
        {{"rpm", c.rpm}, {"photos", c.photos->photos}, {"video", c.photos->video}, {"angle_deg", c.angle_deg},
         {"stderr_deg", c.photos->stderr_deg}, {"systematic_deg", c.photos->systematic_deg},
         {"uncertainty_deg", c.uncertainty_deg.value_or(0.0)}, {"measurement", c.photos->record}});
  }
  doc["analysis"] = analyse_campaign(spec, runs);
  return doc;
}

nlohmann::json write_answer(const CampaignSpec& spec, const std::vector<RunRecord>& runs, const std::filesystem::path& out) {
  const nlohmann::json doc = answer_document(spec, runs);
  write_file_atomically(out / "runs.csv", runs_csv(spec, runs));
  write_file_atomically(out / "calibration.json", doc.dump(2) + "\n");
  return doc["analysis"];
}

}  // namespace grancal::campaign
