#include "grancal/report/run_page.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <sstream>
#include <toml++/toml.h>

#include "grancal/core/atomic_file.hpp"
#include "grancal/core/error.hpp"
#include "grancal/report/folders.hpp"
#include "grancal/report/html.hpp"
#include "grancal/report/plots.hpp"

namespace grancal::report {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Everything read from the folder; absent files stay empty and are listed in `problems`.
struct RunFolder {
  fs::path dir;
  std::optional<json> summary;
  std::optional<Columns> series;
  std::optional<Columns> angles;  // angle.csv: every angle sample (schema 2), else series.csv's angle column
  std::optional<std::string> case_toml;
  std::optional<std::string> log;
  bool checkpoint = false;
  std::vector<std::string> problems;
};

RunFolder read_run_folder(const fs::path& dir) {
  RunFolder f;
  f.dir = dir;
  try {
    f.summary = read_json_file(dir / "summary.json");
  } catch (const Error& e) {
    f.problems.push_back(e.what());
  }
  for (const auto& [file, target] : {std::pair{"series.csv", &f.series}, std::pair{"angle.csv", &f.angles}}) {
    if (!fs::exists(dir / file)) continue;
    try {
      *target = read_csv_columns(dir / file);
    } catch (const Error& e) {
      f.problems.push_back(e.what());
    }
  }
  f.case_toml = read_text_file(dir / "case.toml");
  f.log = read_text_file(dir / "run.log");
  f.checkpoint = fs::exists(dir / "checkpoint.bin");
  return f;
}

double num(const RunFolder& f, std::initializer_list<const char*> keys) {
  return f.summary ? number_at(*f.summary, keys) : std::nan("");
}

std::string text_at(const RunFolder& f, const char* key) {
  if (!f.summary) return "";
  const json* v = find_at(*f.summary, key);
  return v != nullptr && v->is_string() ? v->get<std::string>() : "";
}

bool has_angle(const RunFolder& f) { return f.summary && std::isfinite(num(f, {"angle_deg.mean"})); }

// The window the headline angle averages: window.from_s .. window.to_s (schema 2), else
// steady_from_s .. the end (schema 1; from 0 when the run never became steady).
std::optional<SteadyWindow> steady_window(const RunFolder& f) {
  if (!has_angle(f)) return std::nullopt;
  double from = num(f, {"window.from_s", "steady_from_s"});
  const double to = num(f, {"window.to_s", "simulated_s"});
  if (!std::isfinite(from)) from = 0.0;
  if (!std::isfinite(to) || !(to > from)) return std::nullopt;
  return SteadyWindow{from, to, num(f, {"angle_deg.mean"}), num(f, {"angle_deg.stderr"})};
}

// Shade the window: a tested steady state (schema 1 and 2) or any named window (schema 2).
bool window_is_chosen(const RunFolder& f) {
  if (!f.summary) return false;
  if (f.summary->value("steady", false)) return true;
  const json* rule = find_at(*f.summary, "window.rule");
  return rule != nullptr && rule->is_string() && rule->get<std::string>() != "insufficient_data";
}

std::string window_text(const RunFolder& f) {
  if (!f.summary) return "";
  const json* note = find_at(*f.summary, "window.note");
  if (note != nullptr && note->is_string()) return note->get<std::string>();
  return f.summary->value("steady", false) ? "the steady window" : "the angle never became steady: every sample";
}

std::vector<TimePoint> column_points(const Columns& c, const std::vector<double>& t, std::initializer_list<const char*> names) {
  std::vector<TimePoint> out;
  const std::vector<double>* v = c.find(names);
  if (v == nullptr) return out;
  for (std::size_t i = 0; i < t.size() && i < v->size(); ++i) out.push_back({t[i], (*v)[i]});
  return out;
}

// Status banner: what happened to the run, in one line.
void set_status(Page& page, const RunFolder& f, const RunPageOptions& o) {
  const double lost = num(f, {"lost_particles"});
  const std::string lost_text = std::isfinite(lost) && lost > 0 ? fmt::format("; {} particle(s) LOST (left the drum)", lost) : "";
  if (!o.failure.empty()) {
    page.set_status("bad", "The run failed: " + o.failure + ". The page shows what the folder holds.");
  } else if (!f.summary && f.checkpoint) {
    page.set_status("warn", "Interrupted: the run stopped before the end and left checkpoint.bin; continue it with "
                            "grancal run --resume " + f.dir.string() + ". The page shows what exists so far.");
  } else if (!f.summary) {
    page.set_status("bad", "No summary.json: the run failed or is still running. The page shows what exists so far.");
  } else if (f.summary->contains("settled_bed")) {
    page.set_status("ok", "Settle-only run: the settled bed was written to " + text_at(f, "settled_bed") + lost_text);
  } else if (!has_angle(f)) {
    page.set_status("warn", "Finished, but no angle of repose was measured" + lost_text);
  } else {
    const bool steady = f.summary->value("steady", true);
    page.set_status(steady && lost_text.empty() ? "ok" : "warn",
                    fmt::format("Finished: dynamic angle of repose {:.2f} ± {:.2f}° (mean over {}, ± its standard error{}){}",
                                num(f, {"angle_deg.mean"}), num(f, {"angle_deg.stderr"}), window_text(f),
                                steady ? "" : "; not a tested steady state", lost_text));
  }
}

std::string seconds_text(double s) {
  if (!std::isfinite(s)) return "-";
  if (s >= 3600) return fmt::format("{:.1f} h", s / 3600);
  if (s >= 120) return fmt::format("{:.1f} min", s / 60);
  return fmt::format("{:.3g} s", s);
}

void add_cards(Page& page, const RunFolder& f) {
  if (!f.summary) return;
  std::vector<Card> cards;
  if (has_angle(f))
    cards.push_back({"angle of repose", fmt::format("{:.2f}°", num(f, {"angle_deg.mean"})),
                     fmt::format("± {:.2f}° s.e., {} samples", num(f, {"angle_deg.stderr"}), num(f, {"angle_deg.samples"}))});
  if (!text_at(f, "regime").empty()) cards.push_back({"regime", text_at(f, "regime"), ""});
  cards.push_back({"drum speed", fmt::format("{} rpm", number_text(num(f, {"rpm"}))),
                   fmt::format("Froude {}, critical {} rpm", number_text(num(f, {"froude"}), 3), number_text(num(f, {"critical_rpm"}), 3))});
  const double lost = num(f, {"lost_particles"});
  cards.push_back({"particles", number_text(num(f, {"particles"}), 6), fmt::format("{} lost", number_text(lost, 6))});
  cards.push_back({"time step", fmt::format("{:.1f}% of Rayleigh", 100.0 * num(f, {"dt_over_rayleigh"})),
                   fmt::format("dt {} s, {} steps per contact", number_text(num(f, {"dt_s"}), 3),
                               number_text(num(f, {"steps_per_contact"}), 3))});
  cards.push_back({"simulated", seconds_text(num(f, {"simulated_s"})), "of rotation"});
  cards.push_back({"wall time", seconds_text(num(f, {"wall_s"})),
                   fmt::format("{} particle-steps/s, {} threads", number_text(num(f, {"particle_steps_per_s"}), 3),
                               number_text(num(f, {"threads"})))});
  page.add_cards(cards);
}

std::string kv_table(const std::vector<std::pair<std::string, std::string>>& rows) {
  std::string out = "<table class=\"kv\"><tbody>";
  for (const auto& [k, v] : rows) out += "<tr><td>" + escape(k) + "</td><td>" + escape(v) + "</td></tr>";
  return out + "</tbody></table>\n";
}

std::string json_value_text(const json& v) {
  if (v.is_number_float()) return number_text(v.get<double>(), 5);
  if (v.is_string()) return v.get<std::string>();
  if (v.is_null()) return "-";
  return v.dump();
}

void add_angle_section(Page& page, const RunFolder& f) {
  std::string body;
  const Columns* source = f.angles && f.angles->find({"time_s"}) && f.angles->find({"angle_deg"}) ? &*f.angles
                          : f.series && f.series->find({"time_s"}) ? &*f.series : nullptr;
  if (source != nullptr) {
    const std::vector<double>& t = *source->find({"time_s"});
    const bool chosen = window_is_chosen(f);
    body += page.plot("angle", angle_time_plot(column_points(*source, t, {"angle_deg"}), steady_window(f), chosen),
                      fmt::format("Line-fit angle of the free surface against time (blue, every sample of {}). {}Orange "
                                  "band: the mean ± its standard error (block averaging) over {}. Drag to pan, scroll to "
                                  "zoom, hover for values.",
                                  f.angles && source == &*f.angles ? "angle.csv" : "series.csv",
                                  chosen ? "Shaded: the window the mean averages. " : "", escape(window_text(f))));
  } else {
    body += "<p class=\"missing\">No angle.csv or series.csv: no angle against time to show.</p>";
  }
  if (f.summary && f.summary->contains("angle_deg") && (*f.summary)["angle_deg"].is_object()) {
    std::vector<std::pair<std::string, std::string>> rows;
    const json& a = (*f.summary)["angle_deg"];
    const std::pair<const char*, const char*> labels[] = {{"mean", "mean (deg)"}, {"stderr", "standard error (deg)"},
                                                          {"std", "standard deviation (deg)"}, {"upper", "upper angle (deg)"},
                                                          {"lower", "lower angle (deg)"}, {"upper_lower_mean", "(upper + lower) / 2 (deg)"},
                                                          {"dynamic", "dynamic angle (deg)"}, {"samples", "samples in the window"},
                                                          {"block_size", "block size (samples)"}, {"cycles", "complete cycles of the swing"},
                                                          {"all_samples", "samples in all"}};
    for (const auto& [k, label] : labels)
      if (a.contains(k)) rows.emplace_back(label, json_value_text(a[k]));
    for (auto it = a.begin(); it != a.end(); ++it)  // keys added later show too
      if (std::none_of(std::begin(labels), std::end(labels), [&](const auto& l) { return it.key() == l.first; }))
        rows.emplace_back(it.key(), json_value_text(*it));
    if (const json* w = find_at(*f.summary, "window"); w != nullptr && w->is_object())
      for (const char* k : {"rule", "from_s", "to_s", "note"})
        if (w->contains(k)) rows.emplace_back(std::string("window ") + k, json_value_text((*w)[k]));
    if (f.summary->contains("samples_total")) rows.emplace_back("samples in all", json_value_text((*f.summary)["samples_total"]));
    rows.emplace_back("steady from (s)", json_value_text(f.summary->value("steady_from_s", json())));
    rows.emplace_back("first avalanche (s)", json_value_text(f.summary->value("first_avalanche_s", json())));
    if (f.summary->contains("early_stopped")) rows.emplace_back("stopped early", json_value_text((*f.summary)["early_stopped"]));
    body += kv_table(rows);
  }
  page.add_section("Angle of repose", body, "angle");
}

void add_energy_section(Page& page, const RunFolder& f) {
  if (!f.series || f.series->find({"time_s"}) == nullptr) return;
  const std::vector<double>& t = *f.series->find({"time_s"});
  std::vector<NamedSeries> ke;
  const std::pair<const char*, const char*> parts[] = {{"kinetic_translational_j", "translational"},
                                                       {"kinetic_rotational_j", "rotational"}};
  for (const auto& [col, name] : parts)
    if (f.series->find({col}) != nullptr) ke.push_back({name, column_points(*f.series, t, {col})});
  std::string body = "<div class=\"grid2\">";
  if (!ke.empty())
    body += page.plot("energy", lines_plot(ke, "kinetic energy (J)", "kinetic energy"),
                      "Kinetic energy of the particles against time, translational and rotational.");
  if (f.series->find({"drive_torque_N_m", "drive_torque_nm"}) != nullptr) {
    std::optional<SteadyWindow> w = steady_window(f);
    if (w) w->mean = num(f, {"mean_drive_torque_N_m", "mean_drive_torque_nm"}), w->stderr_ = 0.0;
    if (w && !std::isfinite(w->mean)) w.reset();
    const bool chosen = window_is_chosen(f);
    body += page.plot("torque", torque_plot(column_points(*f.series, t, {"drive_torque_N_m", "drive_torque_nm"}), w, chosen),
                      "Torque the walls exert on the bed about the axis against time; brown: its mean over " +
                          escape(window_text(f)) + ".");
  }
  page.add_section("Energy and drive torque", body + "</div>", "energy");
}

void add_pictures(Page& page, const RunFolder& f) {
  std::string body;
  std::vector<fs::path> images;
  if (fs::exists(f.dir / "snapshot.png")) images.push_back(f.dir / "snapshot.png");
  for (const auto& e : fs::directory_iterator(f.dir))
    if (e.is_regular_file() && e.path().extension() == ".png" && e.path().filename() != "snapshot.png") images.push_back(e.path());
  std::sort(images.begin() + (images.empty() || images.front().filename() != "snapshot.png" ? 0 : 1), images.end());
  body += "<div class=\"grid2\">";
  for (const fs::path& p : images) {
    const std::optional<std::string> uri = png_data_uri(p);
    if (!uri) continue;
    const std::string name = p.filename().string();
    const std::string caption =
        name == "snapshot.png" ? "snapshot.png: the last cross-section seen along the drum axis, particles coloured by speed "
                                 "(the velocity cross-section, colour bar in m/s), with the fitted free surface and its angle"
                               : escape(name);
    body += page.figure(*uri, caption, name);
  }
  body += "</div>";
  std::vector<fs::path> frames;
  if (fs::is_directory(f.dir / "frames"))
    for (const auto& e : fs::directory_iterator(f.dir / "frames"))
      if (e.path().extension() == ".png") frames.push_back(e.path());
  std::sort(frames.begin(), frames.end());
  if (!frames.empty()) {
    body += fmt::format("<h3>Frames ({} in frames/, {} shown)</h3><div class=\"frames\">", frames.size(), std::min<std::size_t>(frames.size(), 8));
    const std::size_t shown = std::min<std::size_t>(frames.size(), 8);
    for (std::size_t k = 0; k < shown; ++k) {
      const std::size_t i = shown == 1 ? 0 : k * (frames.size() - 1) / (shown - 1);
      if (const auto uri = png_data_uri(frames[i])) body += page.figure(*uri, escape(frames[i].filename().string()), "frame");
    }
    body += "</div>";
  }
  if (images.empty() && frames.empty()) body = "<p class=\"missing\">No pictures in this folder (snapshot.png is written at the end of a run).</p>";
  page.add_section("Pictures", body, "pictures");
}

void add_regime(Page& page, const RunFolder& f) {
  if (!f.summary) return;
  const std::string regime = text_at(f, "regime");
  std::string body = regime.empty() ? "<p class=\"missing\">No regime in summary.json.</p>"
                                    : "<p class=\"statement\">Regime: <b>" + escape(regime) + "</b></p>";
  const json* feats = find_at(*f.summary, "features");
  if (feats == nullptr) feats = find_at(*f.summary, "regime_features");  // schema 1
  if (feats != nullptr && feats->is_object()) {
    Table t({"feature", "value"});
    for (auto it = feats->begin(); it != feats->end(); ++it)
      t.add({text_cell(it.key()), it->is_number() ? number_cell(it->get<double>(), 4) : text_cell(json_value_text(*it))});
    body += "<p>The features that decided it (see docs/PHYSICS_NOTES.md for the rules):</p>" + t.html();
  }
  page.add_section("Regime", body, "regime");
}

// Numbers in their shortest exact form (0.3, not 0.29999999999999999), arrays inline.
std::string toml_value_text(const toml::node& n) {
  if (const auto* str = n.as_string()) return str->get();
  if (const auto* d = n.as_floating_point()) return fmt::format("{}", d->get());
  if (const auto* a = n.as_array()) {
    std::string out = "[";
    for (std::size_t i = 0; i < a->size(); ++i) out += (i ? ", " : "") + toml_value_text(*a->get(i));
    return out + "]";
  }
  std::ostringstream s;
  n.visit([&](auto&& v) { s << v; });
  return s.str();
}

void flatten(const toml::table& t, const std::string& prefix, std::vector<std::pair<std::string, std::string>>& rows) {
  for (auto&& [k, v] : t) {
    const std::string key = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const auto* sub = v.as_table()) flatten(*sub, key, rows);
    else rows.emplace_back(key, toml_value_text(v));
  }
}

void add_case(Page& page, const RunFolder& f) {
  std::string body;
  if (f.summary) {
    body += "<h3>Time step</h3>" +
            kv_table({{"dt (s)", number_text(num(f, {"dt_s"}), 4)},
                      {"Rayleigh time (s)", number_text(num(f, {"rayleigh_time_s"}), 4)},
                      {"dt / Rayleigh time", number_text(num(f, {"dt_over_rayleigh"}), 3)},
                      {"contact time (s)", number_text(num(f, {"contact_time_s"}), 4)},
                      {"steps per contact", number_text(num(f, {"steps_per_contact"}), 3)},
                      {"fill fraction", number_text(num(f, {"fill_fraction"}), 3)},
                      {"settling (s)", number_text(num(f, {"settle_s"}), 4)}});
  }
  if (f.case_toml) {
    try {
      const toml::table root = toml::parse(*f.case_toml, std::string_view((f.dir / "case.toml").string()));
      body += "<div class=\"grid2\">";
      for (auto&& [k, v] : root) {
        std::vector<std::pair<std::string, std::string>> rows;
        if (const auto* t = v.as_table()) flatten(*t, "", rows);
        else rows.emplace_back(std::string(k.str()), toml_value_text(v));
        body += "<div><h3>[" + escape(k.str()) + "]</h3>" + kv_table(rows) + "</div>";
      }
      body += "</div>";
    } catch (const toml::parse_error& e) {
      body += "<p class=\"missing\">case.toml could not be read: " + escape(e.description()) + "</p>";
    }
    body += "<details><summary>case.toml as written</summary><pre>" + escape(*f.case_toml) + "</pre></details>";
  } else {
    body += "<p class=\"missing\">No case.toml in this folder.</p>";
  }
  page.add_section("Case: materials, contact law, drum, speed", body, "case");
}

// Warnings: lost particles, the warning lines of run.log, problems reading the folder.
void add_warnings(Page& page, const RunFolder& f) {
  std::vector<std::string> lines = f.problems;
  const double lost = num(f, {"lost_particles"});
  if (std::isfinite(lost) && lost > 0) lines.push_back(fmt::format("{} particle(s) left the drum and were removed", lost));
  if (f.summary && f.summary->contains("warnings") && (*f.summary)["warnings"].is_array())
    for (const json& w : (*f.summary)["warnings"]) lines.push_back(json_value_text(w));
  if (f.log) {
    std::istringstream in(*f.log);
    std::string line;
    while (std::getline(in, line))
      if (line.find("warn") != std::string::npos || line.find("error") != std::string::npos || line.find("LOST") != std::string::npos)
        lines.push_back(line);
  }
  std::string body;
  if (lines.empty()) {
    body = "<p>None recorded" + std::string(f.log ? " (run.log holds no warning)" : "") + ".</p>";
  } else {
    body = "<ul>";
    for (const std::string& l : lines) body += "<li><code>" + escape(l) + "</code></li>";
    body += "</ul>";
  }
  page.add_section("Lost particles and warnings", body, "warnings");
}

void add_files(Page& page, const RunFolder& f) {
  std::string body = "<ul>";
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(f.dir))
    if (e.is_regular_file() && e.path().filename() != "report.html") files.push_back(e.path().filename());
  std::sort(files.begin(), files.end());
  for (const fs::path& p : files) {
    const auto size = fs::file_size(f.dir / p);
    body += "<li><a href=\"" + escape(p.string()) + "\">" + escape(p.string()) + "</a> <span class=\"note\">(" +
            number_text(static_cast<double>(size) / 1024.0, 3) + " KiB)</span></li>";
  }
  page.add_section("Files in the folder", body + "</ul><p>Open run.pvd in ParaView for the particles and walls in 3D.</p>", "files");
}

}  // namespace

std::string run_page_html(const fs::path& dir, const RunPageOptions& options) {
  if (!fs::is_directory(dir)) throw Error("report: '" + dir.string() + "' is not a folder");
  const RunFolder f = read_run_folder(dir);
  std::string name = text_at(f, "case");
  if (name.empty()) name = dir.filename().string();
  Page page("Run " + name, dir.string());
  set_status(page, f, options);
  add_cards(page, f);
  add_angle_section(page, f);
  add_energy_section(page, f);
  add_pictures(page, f);
  add_regime(page, f);
  add_case(page, f);
  add_warnings(page, f);
  add_files(page, f);
  const fs::path parent = fs::absolute(dir).lexically_normal().parent_path();
  if (parent.filename() == "runs" && fs::exists(parent.parent_path() / "campaign.sqlite"))
    page.add_section("Campaign", "<p><a id=\"back\" href=\"../../report.html\">back to the campaign's page</a></p>", "campaign");
  return page.render();
}

fs::path write_run_page(const fs::path& dir, const RunPageOptions& options) {
  const fs::path out = dir / "report.html";
  write_file_atomically(out, run_page_html(dir, options));
  return out;
}

}  // namespace grancal::report
