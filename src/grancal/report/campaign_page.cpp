#include "grancal/report/campaign_page.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <map>
#include <set>

#include "grancal/campaign/job.hpp"
#include "grancal/campaign/store.hpp"
#include "grancal/core/atomic_file.hpp"
#include "grancal/core/error.hpp"
#include "grancal/report/folders.hpp"
#include "grancal/report/html.hpp"
#include "grancal/report/run_page.hpp"

namespace grancal::report {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using campaign::RunRecord;

struct CampaignFolder {
  fs::path dir;
  std::string name;
  std::vector<std::string> names;  // parameters
  std::vector<RunRecord> runs;
  std::optional<json> calibration;
  json analysis;                   // calibration.json's "analysis" (null if absent)
  std::vector<Measured> measured;
  std::map<int, double> threads;   // run -> threads from its summary.json
  double fill_cpu_s = 0;           // settled beds (reused fills)
  int fills = 0;
  int unfinished = 0;              // run folders without a record
  std::vector<std::string> problems;
};

std::vector<Measured> measured_from(const json& analysis) {
  std::vector<Measured> out;
  const json* rows = find_at(analysis, "best_overall.per_condition");
  if (rows != nullptr && rows->is_array()) {
    for (const json& r : *rows) out.push_back({number_at(r, {"condition"}), number_at(r, {"measured"}), number_at(r, {"uncertainty"})});
    return out;
  }
  rows = find_at(analysis, "per_condition_best");
  if (rows != nullptr && rows->is_array())
    for (const json& r : *rows) out.push_back({number_at(r, {"condition"}), number_at(r, {"measured"}), 0.0});
  return out;
}

double summary_number(const fs::path& file, const char* key, double fallback) {
  try {
    const std::optional<json> j = read_json_file(file);
    if (!j) return fallback;
    const double v = number_at(*j, {key});
    return std::isfinite(v) ? v : fallback;
  } catch (const Error&) {
    return fallback;
  }
}

CampaignFolder read_campaign_folder(const fs::path& dir, const std::optional<CampaignContext>& ctx) {
  CampaignFolder f;
  f.dir = dir;
  {
    const campaign::Store store = campaign::Store::open_read_only(dir / "campaign.sqlite");
    f.name = store.campaign_name();
    f.names = store.parameter_names();
    f.runs = store.runs();
  }
  try {
    f.calibration = read_json_file(dir / "calibration.json");
  } catch (const Error& e) {
    f.problems.push_back(e.what());
  }
  if (f.calibration && f.calibration->contains("analysis")) f.analysis = (*f.calibration)["analysis"];
  if (ctx && !ctx->complete && ctx->answer_so_far) f.analysis = *ctx->answer_so_far;  // fresher than an earlier session's file
  f.measured = ctx && !ctx->measured.empty() ? ctx->measured : measured_from(f.analysis);
  std::set<int> recorded;
  for (const RunRecord& r : f.runs) {
    recorded.insert(r.run);
    f.threads[r.run] = summary_number(campaign::run_dir(dir, r.run) / "summary.json", "threads", 1.0);
  }
  if (fs::is_directory(dir / "runs"))
    for (const auto& e : fs::directory_iterator(dir / "runs")) {
      const std::string n = e.path().filename().string();
      if (!e.is_directory() || n.rfind("run_", 0) != 0) continue;
      const int run = std::atoi(n.c_str() + 4);
      if (!recorded.count(run)) ++f.unfinished;
    }
  if (fs::is_directory(dir / "beds"))
    for (const auto& e : fs::directory_iterator(dir / "beds")) {
      const fs::path s = e.path() / "summary.json";
      if (!fs::exists(s)) continue;
      ++f.fills;
      f.fill_cpu_s += summary_number(s, "wall_s", 0.0) * summary_number(s, "threads", 1.0);
    }
  return f;
}

int count_status(const CampaignFolder& f, const char* status) {
  return static_cast<int>(std::count_if(f.runs.begin(), f.runs.end(), [&](const RunRecord& r) { return r.status == status; }));
}

double cpu_hours(const CampaignFolder& f) {
  double s = f.fill_cpu_s;
  for (const RunRecord& r : f.runs)
    if (std::isfinite(r.wall_s)) s += r.wall_s * f.threads.at(r.run);
  return s / 3600.0;
}

// A link to the run's page where its folder exists (a run whose fill failed has none).
std::string run_link(const CampaignFolder& f, int run) {
  if (!fs::is_directory(campaign::run_dir(f.dir, run))) return std::to_string(run);
  return fmt::format("<a href=\"runs/run_{0:04d}/report.html\">{1}</a>", run, run);
}

std::vector<RunPoint> run_points(const CampaignFolder& f, std::optional<double> rpm = std::nullopt) {
  std::vector<RunPoint> out;
  for (const RunRecord& r : f.runs)
    if (r.status == "ok" && (!rpm || std::fabs(r.rpm - *rpm) <= 1e-9 * std::max(1.0, std::fabs(*rpm))))
      out.push_back({r.run, r.point, r.rpm, r.angle.mean, r.angle.stderr_, r.params});
  return out;
}

std::optional<std::vector<double>> best_params(const CampaignFolder& f) {
  const json* p = find_at(f.analysis, "best_overall.params");
  if (p == nullptr || !p->is_object()) return std::nullopt;
  std::vector<double> v;
  for (const std::string& n : f.names) {
    if (!p->contains(n) || !(*p)[n].is_number()) return std::nullopt;
    v.push_back((*p)[n].get<double>());
  }
  return v;
}

const json* posterior_of(const CampaignFolder& f) {
  for (const char* k : {"posterior"}) {
    if (const json* p = find_at(f.analysis, k); p != nullptr && p->is_object()) return p;
    if (f.calibration)
      if (const json* p = find_at(*f.calibration, k); p != nullptr && p->is_object()) return p;
  }
  return nullptr;
}

void set_status(Page& page, const CampaignFolder& f, const std::optional<CampaignContext>& ctx) {
  const int done = count_status(f, "ok"), failed = count_status(f, "failed");
  const std::string failed_text = failed > 0 ? fmt::format("; {} failed (see the runs table)", failed) : "";
  if (ctx && !ctx->complete) {
    const std::string so_far =
        ctx->answer_so_far ? fmt::format(" The posterior, region, maps and best fits below are the answer of the {} runs "
                                         "finished so far, not yet the campaign's: it writes its answer at its end.",
                                         ctx->answer_so_far_runs)
                           : std::string();
    page.set_status("warn", fmt::format("In progress: {} of {}{} runs finished, {} running{}.{} This page reloads itself every {} s "
                                        "(last written {}; if that is long ago, the campaign was stopped: grancal report "
                                        "rewrites the page).",
                                        done + failed, ctx->search ? "at most " : "",
                                        ctx->total >= 0 ? std::to_string(ctx->total) : "?", ctx->running, failed_text, so_far,
                                        ctx->refresh_s, utc_now_text()));
  } else if (done == 0) {
    page.set_status("bad", fmt::format("No run of this campaign has finished successfully ({} failed, {} unfinished): "
                                       "nothing to calibrate yet.", failed, f.unfinished));
  } else if (f.analysis.is_null()) {
    page.set_status("warn", fmt::format("{} runs finished{}, but there is no calibration.json: the campaign is still running, "
                                        "was interrupted (continue with grancal calibrate ... --resume), or ran with --no-answer.",
                                        done, failed_text));
  } else {
    page.set_status(failed > 0 ? "warn" : "ok", fmt::format("Complete: {} runs finished{}.", done, failed_text));
  }
}

void add_cards(Page& page, const CampaignFolder& f, const std::optional<CampaignContext>& ctx) {
  const int done = count_status(f, "ok"), failed = count_status(f, "failed");
  std::vector<Card> cards;
  const std::string total = ctx && ctx->total >= 0 ? std::to_string(ctx->total) : "";
  cards.push_back({"runs done", std::to_string(done), total.empty() ? "" : "of " + total + " planned"});
  if (ctx) cards.push_back({"running", std::to_string(ctx->running), "runs and fills"});
  else cards.push_back({"unfinished", std::to_string(f.unfinished), "run folders without a result"});
  cards.push_back({"failed", std::to_string(failed), ""});
  const double h = cpu_hours(f);
  cards.push_back({"CPU time", h >= 2 ? fmt::format("{:.3g} h", h) : h * 60 >= 2 ? fmt::format("{:.3g} min", h * 60) : fmt::format("{:.3g} s", h * 3600),
                   f.fills > 0 ? fmt::format("runs and {} fills, wall time x threads", f.fills) : "wall time x threads"});
  if (const auto best = best_params(f)) {
    std::string v;
    for (std::size_t k = 0; k < f.names.size(); ++k) v += (k ? ", " : "") + f.names[k] + " " + number_text((*best)[k], 3);
    cards.push_back({"best fit", v, fmt::format("objective {}", number_text(number_at(f.analysis, {"best_overall.objective"}), 3))});
  }
  const double frac = number_at(f.analysis, {"acceptable_region.fraction"});
  if (std::isfinite(frac))
    cards.push_back({"acceptable region", fmt::format("{:.1f}%", 100 * frac),
                     fmt::format("of the plane within {} sigma", number_text(number_at(f.analysis, {"acceptable_region.coverage_sigma"}), 2))});
  page.add_cards(cards);
}

std::vector<Predicted> best_fit_curve(const CampaignFolder& f) {
  std::vector<Predicted> out;
  const json* rows = find_at(f.analysis, "best_overall.per_condition");
  if (rows != nullptr && rows->is_array())
    for (const json& r : *rows) out.push_back({number_at(r, {"condition"}), number_at(r, {"predicted"}), number_at(r, {"predicted_sd"})});
  std::sort(out.begin(), out.end(), [](const Predicted& a, const Predicted& b) { return a.rpm < b.rpm; });
  return out;
}

// The run of a Table 7 row: the analysis numbers runs by parameter set (the thesis's Table 4
// "Run"), so the run is the one of that set at the row's speed.
const RunRecord* table7_run(const CampaignFolder& f, const json& row) {
  if (!row.contains("run") || !row["run"].is_number()) return nullptr;
  const int set = row["run"].get<int>();
  const double rpm = number_at(row, {"condition"});
  for (const RunRecord& rec : f.runs)
    if (rec.point == set && std::fabs(rec.rpm - rpm) <= 1e-9 * std::max(1.0, std::fabs(rpm)) && rec.status == "ok") return &rec;
  return nullptr;
}

std::vector<RunPoint> table7_points(const CampaignFolder& f) {
  std::vector<RunPoint> out;
  const json* rows = find_at(f.analysis, "per_condition_best");
  if (rows == nullptr || !rows->is_array()) return out;
  for (const json& r : *rows)
    if (const RunRecord* rec = table7_run(f, r))
      out.push_back({rec->run, rec->point, rec->rpm, rec->angle.mean, rec->angle.stderr_, rec->params});
  return out;
}

// Predicted angle-against-speed curves of posterior samples, when the posterior gives them
// ("samples.predicted": one array of {condition, angle} per sample).
std::vector<std::vector<Predicted>> posterior_curves(const CampaignFolder& f) {
  std::vector<std::vector<Predicted>> out;
  const json* post = posterior_of(f);
  if (post == nullptr) return out;
  const json* pred = find_at(*post, "samples.predicted");
  if (pred == nullptr || !pred->is_array()) return out;
  for (const json& s : *pred) {
    if (!s.is_array()) continue;
    std::vector<Predicted> curve;
    for (const json& p : s) curve.push_back({number_at(p, {"condition"}), number_at(p, {"angle", "predicted"}), 0.0});
    out.push_back(curve);
  }
  return out;
}

void add_angle_speed(Page& page, const CampaignFolder& f) {
  const std::vector<RunPoint> runs = run_points(f);
  const std::vector<std::vector<Predicted>> post = posterior_curves(f);
  std::string caption = fmt::format("Angle against drum speed: the {} successful runs (dots, coloured by {}), the measurements "
                                    "(black diamonds, ± their uncertainty)",
                                    runs.size(), f.names.empty() ? "-" : f.names.front());
  if (!f.analysis.is_null()) caption += ", the best single fit (red line, band ± the surrogate's sd) and Table 7's closest run per speed (orange rings)";
  if (!post.empty()) caption += fmt::format(", and {} posterior samples (purple)", post.size());
  caption += ". Hover a dot for its run and parameters.";
  page.add_section("Angle against speed",
                   page.plot("angle_speed", angle_speed_plot(runs, f.names, f.measured, best_fit_curve(f), table7_points(f), post),
                             escape(caption)),
                   "angle-speed");
}

void add_maps(Page& page, const CampaignFolder& f) {
  const json* maps = find_at(f.analysis, "maps");
  if (maps == nullptr || !maps->is_object() || f.names.size() != 2) {
    if (f.names.size() == 2 && !f.analysis.is_null())
      page.add_section("Maps over the friction plane", "<p class=\"missing\">calibration.json holds no surrogate maps (written by an "
                                                       "older grancal): run grancal calibrate ... --resume to analyse again.</p>");
    return;
  }
  const std::string a = f.names[0], b = f.names[1];
  PlaneMap base;
  base.a = a, base.b = b;
  if (const json* ax = find_at(*maps, "axes." + a)) base.axis_a = ax->get<std::vector<double>>();
  if (const json* ax = find_at(*maps, "axes." + b)) base.axis_b = ax->get<std::vector<double>>();
  const auto best = best_params(f);
  std::string body = "<p>The surrogate's predicted angle and its misfit z = (predicted − measured) / √(u² + var) over the two "
                     "parameters, one row per speed; white dots: the runs at that speed, red cross: the best single fit. "
                     "On the misfit maps white cells agree (z near 0), red ones predict too high an angle, blue ones too low "
                     "(the colours saturate at |z| = 6).</p>";
  int k = 0;
  for (const json& c : maps->value("per_condition", json::array())) {
    const double rpm = number_at(c, {"condition"});
    const std::vector<RunPoint> runs = run_points(f, rpm);
    PlaneMap pred = base, mis = base;
    pred.values = c.value("predicted", std::vector<double>());
    pred.value_title = "angle (deg)";
    mis.values = c.value("misfit", std::vector<double>());
    mis.value_title = "misfit z";
    mis.diverging = true;
    body += "<div class=\"grid2\">";
    body += page.plot(fmt::format("map_angle_{}", k),
                      plane_map_plot(pred, runs, best, fmt::format("predicted angle at {} rpm", number_text(rpm))), "");
    body += page.plot(fmt::format("map_misfit_{}", k),
                      plane_map_plot(mis, runs, best,
                                     fmt::format("misfit at {} rpm (measured {}°)", number_text(rpm),
                                                 number_text(number_at(c, {"measured"}), 4))),
                      "");
    body += "</div>";
    ++k;
  }
  page.add_section("Maps over the friction plane", body, "maps");
}

double cell_size(const std::vector<std::vector<double>>& pts, std::size_t axis, double fallback) {
  std::set<double> v;
  for (const auto& p : pts)
    if (p.size() > axis) v.insert(p[axis]);
  double best = fallback;
  for (auto it = v.begin(); it != v.end() && std::next(it) != v.end(); ++it) best = std::min(best, *std::next(it) - *it);
  return best;
}

void add_region(Page& page, const CampaignFolder& f) {
  if (f.analysis.is_null()) return;
  std::string body;
  const json* post = posterior_of(f);
  // the identifiability statement
  std::vector<std::string> lines;
  const json* ident = find_at(f.analysis, "identifiability");
  if (ident == nullptr && post != nullptr) ident = find_at(*post, "identifiability");
  if (ident != nullptr && ident->is_object()) {
    // "lines" holds each parameter's verdict (what "summary" joins into one sentence), the
    // trade-offs and the further measurements: show the summary only when there are no lines
    if (const json* ls = find_at(*ident, "lines"); ls != nullptr && ls->is_array())
      for (const json& l : *ls) if (l.is_string()) lines.push_back(l.get<std::string>());
    if (const json* s = find_at(*ident, "summary"); lines.empty() && s != nullptr && s->is_string())
      lines.push_back(s->get<std::string>());
  } else if (ident != nullptr && ident->is_string()) {
    lines.push_back(ident->get<std::string>());
  }
  const json* reg = find_at(f.analysis, "acceptable_region");
  const json* axes = find_at(f.analysis, "maps.axes");
  if (lines.empty() && reg != nullptr) {
    const double count = number_at(*reg, {"count"}), sigma = number_at(*reg, {"coverage_sigma"});
    if (count == 0) {
      lines.push_back(fmt::format("No parameter set agrees with every measurement within {} sigma: the best fit is a compromise, "
                                  "and the model or the measurements need a second look.", number_text(sigma, 2)));
    } else {
      for (const std::string& n : f.names) {
        const json* r = find_at(*reg, "ranges." + n);
        if (r == nullptr || !r->is_array() || r->size() != 2) continue;
        const double lo = (*r)[0].get<double>(), hi = (*r)[1].get<double>();
        std::string share;
        if (axes != nullptr && axes->contains(n) && (*axes)[n].size() >= 2) {
          const double b0 = (*axes)[n].front().get<double>(), b1 = (*axes)[n].back().get<double>();
          share = fmt::format(", {:.0f}% of the range searched ({} to {})", 100.0 * (hi - lo) / (b1 - b0), number_text(b0, 3),
                              number_text(b1, 3));
        }
        lines.push_back(fmt::format("{}: values from {} to {} agree with every measurement within {} sigma{}.", n,
                                    number_text(lo, 3), number_text(hi, 3), number_text(sigma, 2), share));
      }
    }
  }
  for (const std::string& l : lines) body += "<p class=\"statement\">" + escape(l) + "</p>";
  if (f.names.size() == 2) {
    std::vector<PlaneRegion> regions;
    double da = 0, db = 0;
    const json* grid = post != nullptr ? find_at(*post, "grid") : nullptr;
    if (grid != nullptr && grid->contains("credibility") && find_at(*grid, "axes." + f.names[0]) != nullptr &&
        find_at(*grid, "axes." + f.names[1]) != nullptr) {
      const auto ax = find_at(*grid, "axes." + f.names[0])->get<std::vector<double>>();
      const auto bx = find_at(*grid, "axes." + f.names[1])->get<std::vector<double>>();
      const auto cred = (*grid)["credibility"].get<std::vector<double>>();
      PlaneRegion r95{"95% credible", {}}, r68{"68% credible", {}};
      for (std::size_t i = 0; i < ax.size(); ++i)
        for (std::size_t j = 0; j < bx.size(); ++j) {
          const std::size_t k = i * bx.size() + j;
          if (k < cred.size() && cred[k] <= 0.95) r95.cells.push_back({ax[i], bx[j]});
          if (k < cred.size() && cred[k] <= 0.68) r68.cells.push_back({ax[i], bx[j]});
        }
      da = ax.size() > 1 ? ax[1] - ax[0] : 1.0;
      db = bx.size() > 1 ? bx[1] - bx[0] : 1.0;
      regions = {r95, r68};
    } else if (reg != nullptr && reg->contains("points") && (*reg)["points"].is_array()) {
      PlaneRegion r{fmt::format("acceptable ({} sigma)", number_text(number_at(*reg, {"coverage_sigma"}), 2)), {}};
      for (const json& p : (*reg)["points"]) r.cells.push_back(p.get<std::vector<double>>());
      const double g = std::round(std::sqrt(number_at(*reg, {"grid_points"})));
      double fa = 1.0, fb = 1.0;
      if (axes != nullptr && axes->contains(f.names[0]) && axes->contains(f.names[1]) && g > 1) {
        fa = ((*axes)[f.names[0]].back().get<double>() - (*axes)[f.names[0]].front().get<double>()) / (g - 1);
        fb = ((*axes)[f.names[1]].back().get<double>() - (*axes)[f.names[1]].front().get<double>()) / (g - 1);
      }
      da = cell_size(r.cells, 0, fa);
      db = cell_size(r.cells, 1, fb);
      regions = {r};
    }
    if (!regions.empty())
      body += page.plot("region", region_plot(f.names[0], f.names[1], da, db, regions, run_points(f), best_params(f)),
                        grid != nullptr ? "The posterior's credible regions over the two parameters (highest density), the runs "
                                          "(white dots) and the best fit (red cross)."
                                        : "The acceptable region: the grid points whose surrogate prediction agrees with every "
                                          "measurement (blue), the runs (white dots) and the best fit (red cross).");
  }
  page.add_section(post != nullptr ? "Credible region and identifiability" : "Acceptable region and identifiability", body, "region");
}

void add_best_and_table7(Page& page, const CampaignFolder& f) {
  if (f.analysis.is_null()) return;
  std::string body;
  const json* rows = find_at(f.analysis, "per_condition_best");
  if (rows != nullptr && rows->is_array()) {
    std::vector<std::string> header{"rpm", "measured (deg)", "set", "run"};
    for (const std::string& n : f.names) header.push_back(n);
    header.insert(header.end(), {"simulated (deg)", "error (deg)"});
    Table t(header, "table7");
    for (const json& r : *rows) {
      std::vector<Cell> row{number_cell(number_at(r, {"condition"})), number_cell(number_at(r, {"measured"}))};
      row.push_back(r.contains("run") && r["run"].is_number() ? number_cell(r["run"].get<double>()) : text_cell("-"));
      const RunRecord* rec = table7_run(f, r);
      row.push_back(rec != nullptr ? html_cell(run_link(f, rec->run), rec->run) : text_cell("-"));
      for (const std::string& n : f.names) row.push_back(number_cell(number_at(r, {("params." + n).c_str()}), 3));
      row.push_back(number_cell(number_at(r, {"simulated"})));
      row.push_back(number_cell(number_at(r, {"error"}), 3));
      t.add(row);
    }
    body += "<h3>Per-speed best runs (the thesis's Table 7 layout)</h3>" + t.html();
  }
  const json* per = find_at(f.analysis, "best_overall.per_condition");
  if (per != nullptr && per->is_array()) {
    Table t({"rpm", "measured (deg)", "u (deg)", "predicted (deg)", "predicted sd (deg)", "agrees"});
    for (const json& c : *per)
      t.add({number_cell(number_at(c, {"condition"})), number_cell(number_at(c, {"measured"})), number_cell(number_at(c, {"uncertainty"}), 3),
             number_cell(number_at(c, {"predicted"})), number_cell(number_at(c, {"predicted_sd"}), 3),
             c.value("within_uncertainty", false) ? text_cell("yes", "ok") : text_cell("no", "failed")});
    body += "<h3>Best single parameter set at every speed (surrogate minimiser)</h3>" + t.html();
  }
  if (const json* post = posterior_of(f)) {
    if (const json* marg = find_at(*post, "marginals"); marg != nullptr && marg->is_object()) {
      Table t({"parameter", "MAP", "mean", "sd", "68% interval", "95% interval"});
      for (const std::string& n : f.names) {
        const json* m = find_at(*marg, n);
        if (m == nullptr) continue;
        const auto interval = [&](const char* k) {
          const json* i = find_at(*m, k);
          return i != nullptr && i->is_array() && i->size() == 2
                     ? number_text((*i)[0].get<double>(), 3) + " – " + number_text((*i)[1].get<double>(), 3)
                     : std::string("-");
        };
        t.add({text_cell(n), number_cell(number_at(*post, {("map.params." + n).c_str()}), 4), number_cell(number_at(*m, {"mean"}), 4),
               number_cell(number_at(*m, {"sd"}), 3), text_cell(interval("interval_68")), text_cell(interval("interval_95"))});
      }
      body += "<h3>Posterior</h3>" + t.html();
    }
  }
  if (const json* s = find_at(f.analysis, "surrogate"); s != nullptr && s->is_object()) {
    body += fmt::format("<p>Surrogate: {}, {} runs; leave-one-out RMSE {}°, largest error {}°, {:.0f}% within 2 sd.</p>",
                        escape(s->value("kind", std::string("?"))), number_text(number_at(*s, {"points"})),
                        number_text(number_at(*s, {"loo_rmse"}), 3), number_text(number_at(*s, {"loo_max_abs_error"}), 3),
                        100.0 * number_at(*s, {"loo_within_2sd"}));
  }
  if (const json* notes = find_at(f.analysis, "notes"); notes != nullptr && notes->is_array() && !notes->empty()) {
    body += "<ul>";
    for (const json& n : *notes) if (n.is_string()) body += "<li>" + escape(n.get<std::string>()) + "</li>";
    body += "</ul>";
  }
  page.add_section("The answer", body, "answer");
}

void add_anova(Page& page, const CampaignFolder& f) {
  const json* fac = find_at(f.analysis, "factorial");
  if (fac == nullptr || !fac->is_array() || fac->empty()) return;
  std::string body;
  for (const json& c : *fac) {
    if (!c.contains("anova")) continue;
    std::string factors;
    if (const json* af = find_at(c, "anova_factors"); af != nullptr && af->is_object())
      for (auto it = af->begin(); it != af->end(); ++it) factors += (factors.empty() ? "" : ", ") + it.key() + " = " + it->get<std::string>();
    Table t({"source", "sum of squares", "dof", "mean square", "F", "p"});
    for (const json& r : c["anova"])
      t.add({text_cell(r.value("source", std::string())), number_cell(number_at(r, {"sum_squares"})), number_cell(number_at(r, {"dof"})),
             number_cell(number_at(r, {"mean_square"})), number_cell(number_at(r, {"f"})), number_cell(number_at(r, {"p"}), 3)});
    body += fmt::format("<h3>{} rpm: {} runs, {} replicate(s) per cell ({})</h3>", number_text(number_at(c, {"condition"})),
                        number_text(number_at(c, {"runs"})), number_text(number_at(c, {"replicates"})), escape(factors)) +
            t.html();
  }
  if (!body.empty()) page.add_section("Analysis of variance (full factorial)", body, "anova");
}

void add_runs_table(Page& page, const CampaignFolder& f) {
  std::vector<std::string> header{"run", "set", "rpm"};
  for (const std::string& n : f.names) header.push_back(n);
  header.insert(header.end(), {"status", "angle (deg)", "s.e. (deg)", "regime", "steady from (s)", "wall (s)", "particles", "lost", "message"});
  Table t(header, "runs", true);
  for (const RunRecord& r : f.runs) {
    std::vector<Cell> row{html_cell(run_link(f, r.run), r.run), number_cell(r.point), number_cell(r.rpm)};
    for (double v : r.params) row.push_back(number_cell(v, 3));
    const bool ok = r.status == "ok";
    row.push_back(text_cell(r.status, ok ? "ok" : "failed"));
    row.push_back(ok ? number_cell(r.angle.mean) : number_cell(std::nan("")));
    row.push_back(ok ? number_cell(r.angle.stderr_, 3) : number_cell(std::nan("")));
    row.push_back(text_cell(r.regime));
    row.push_back(number_cell(ok ? r.steady_from_s : std::nan(""), 3));
    row.push_back(number_cell(r.wall_s, 3));
    row.push_back(number_cell(static_cast<double>(r.particles), 6));
    row.push_back(number_cell(static_cast<double>(r.lost_particles), 6));
    row.push_back(text_cell(r.message));
    t.add(row);
  }
  std::string body = t.rows() == 0 ? "<p class=\"missing\">No run has finished yet.</p>"
                                   : "<p>Click a column's title to sort; a run's number opens its own page.</p>" + t.html();
  page.add_section(fmt::format("Runs ({})", f.runs.size()), body, "runs-section");
}

void add_files(Page& page, const CampaignFolder& f) {
  std::string body = "<ul>";
  for (const char* n : {"calibration.json", "runs.csv", "campaign.sqlite"})
    if (fs::exists(f.dir / n)) body += fmt::format("<li><a href=\"{0}\">{0}</a></li>", n);
  for (const std::string& p : f.problems) body += "<li class=\"failed\">" + escape(p) + "</li>";
  page.add_section("Files", body + "</ul>", "files");
}

}  // namespace

std::string campaign_page_html(const fs::path& dir, const std::optional<CampaignContext>& ctx) {
  const CampaignFolder f = read_campaign_folder(dir, ctx);
  std::string design;
  if (f.calibration) design = f.calibration->value("campaign", json::object()).value("design", std::string());
  Page page("Calibration " + f.name, dir.string() + (design.empty() ? "" : " · " + design + " design") + " · parameters " +
                                         [&] { std::string s; for (const auto& n : f.names) s += (s.empty() ? "" : ", ") + n; return s; }());
  if (ctx && !ctx->complete) page.set_refresh(ctx->refresh_s);
  set_status(page, f, ctx);
  add_cards(page, f, ctx);
  add_angle_speed(page, f);
  add_region(page, f);
  add_maps(page, f);
  add_best_and_table7(page, f);
  add_anova(page, f);
  add_runs_table(page, f);
  add_files(page, f);
  return page.render();
}

fs::path write_campaign_page(const fs::path& dir, const std::optional<CampaignContext>& ctx) {
  const std::string html = campaign_page_html(dir, ctx);
  const campaign::Store store = campaign::Store::open_read_only(dir / "campaign.sqlite");
  for (const RunRecord& r : store.runs()) {
    const fs::path run = campaign::run_dir(dir, r.run);
    if (fs::is_directory(run) && !fs::exists(run / "report.html")) {
      RunPageOptions o;
      if (r.status != "ok") o.failure = r.message.empty() ? "recorded as failed by the campaign" : r.message;
      write_run_page(run, o);
    }
  }
  const fs::path out = dir / "report.html";
  write_file_atomically(out, html);
  return out;
}

}  // namespace grancal::report
