#include "grancal/campaign/campaign_spec.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <toml++/toml.h>

#include "grancal/campaign/expression.hpp"
#include "grancal/campaign/photo_condition.hpp"
#include "grancal/core/error.hpp"

namespace grancal::campaign {
namespace {

// Reads one TOML table, remembering which keys were used, so that leftovers are reported
// as unknown keys with their line.
class TableReader {
 public:
  TableReader(const toml::table& table, std::string path, std::string file)
      : table_(table), path_(std::move(path)), file_(std::move(file)) {}

  SourceLocation where(const toml::node& n) const {
    return {file_, static_cast<int>(n.source().begin.line), static_cast<int>(n.source().begin.column)};
  }
  SourceLocation where() const { return where(table_); }
  std::string dotted(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  const toml::node* get(const std::string& key) {
    used_.insert(key);
    return table_.get(key);
  }
  const toml::node& require(const std::string& key) {
    const toml::node* n = get(key);
    if (!n) throw InputError(where(), "missing key '" + dotted(key) + "'");
    return *n;
  }
  double number(const toml::node& n, const std::string& key) const {
    if (!n.is_number()) throw InputError(where(n), "'" + dotted(key) + "' must be a number");
    return n.value<double>().value();
  }
  std::optional<double> number(const std::string& key) {
    const toml::node* n = get(key);
    if (!n) return std::nullopt;
    return number(*n, key);
  }
  double number(const std::string& key, double fallback) { return number(key).value_or(fallback); }
  int integer(const std::string& key, int fallback) {
    const toml::node* n = get(key);
    if (!n) return fallback;
    if (!n->is_integer()) throw InputError(where(*n), "'" + dotted(key) + "' must be an integer");
    return static_cast<int>(n->value<std::int64_t>().value());
  }
  std::optional<std::string> string(const std::string& key) {
    const toml::node* n = get(key);
    if (!n) return std::nullopt;
    if (!n->is_string()) throw InputError(where(*n), "'" + dotted(key) + "' must be a string");
    return n->value<std::string>().value();
  }
  bool boolean(const std::string& key, bool fallback) {
    const toml::node* n = get(key);
    if (!n) return fallback;
    if (!n->is_boolean()) throw InputError(where(*n), "'" + dotted(key) + "' must be true or false");
    return n->value<bool>().value();
  }
  std::vector<double> numbers(const std::string& key) {
    const toml::node* n = get(key);
    if (!n) return {};
    const toml::array* a = n->as_array();
    if (!a) throw InputError(where(*n), "'" + dotted(key) + "' must be an array of numbers");
    std::vector<double> out;
    for (const toml::node& e : *a) out.push_back(number(e, key));
    return out;
  }
  std::vector<std::string> strings(const std::string& key) {
    const toml::node* n = get(key);
    if (!n) return {};
    const toml::array* a = n->as_array();
    if (!a) throw InputError(where(*n), "'" + dotted(key) + "' must be an array of strings");
    std::vector<std::string> out;
    for (const toml::node& e : *a) {
      if (!e.is_string()) throw InputError(where(e), "'" + dotted(key) + "' must be an array of strings");
      out.push_back(e.value<std::string>().value());
    }
    return out;
  }
  const toml::table* subtable(const std::string& key) {
    const toml::node* n = get(key);
    if (!n) return nullptr;
    if (!n->is_table()) throw InputError(where(*n), "'" + dotted(key) + "' must be a table");
    return n->as_table();
  }
  // Throws for the first key that was never asked for.
  void reject_unknown() const {
    for (auto&& [k, v] : table_) {
      if (!used_.count(std::string(k.str())))
        throw InputError(where(v), "unknown key '" + dotted(std::string(k.str())) + "'");
    }
  }
  const std::string& file() const { return file_; }

 private:
  const toml::table& table_;
  std::string path_;
  std::string file_;
  std::set<std::string> used_;
};

std::string last_component(const std::string& key) {
  const auto dot = key.rfind('.');
  std::string last = dot == std::string::npos ? key : key.substr(dot + 1);
  std::transform(last.begin(), last.end(), last.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return last;
}

// Physical bounds read from the key's name: friction coefficients are >= 0, restitution is
// in (0, 1]. The case parser checks the rest when the base case is loaded.
void check_physical_bounds(const Parameter& p, const SourceLocation& where) {
  const std::string last = last_component(p.key);
  const bool friction = last.find("mu") != std::string::npos || last.find("friction") != std::string::npos;
  const bool restitution = last == "e" || last.find("restitution") != std::string::npos;
  for (double v : {p.lo, p.hi}) {
    if (!std::isfinite(v)) throw InputError(where, fmt::format("parameter '{}': level {} is not finite", p.name, v));
    if (friction && v < 0.0)
      throw InputError(where, fmt::format("parameter '{}' ({}): friction level {} is below 0", p.name, p.key, v));
    if (restitution && (v <= 0.0 || v > 1.0))
      throw InputError(where, fmt::format("parameter '{}' ({}): restitution level {} is outside (0, 1]", p.name, p.key, v));
  }
}

Parameter read_parameter(const toml::table& t, const std::string& file, std::size_t index) {
  TableReader r(t, fmt::format("parameter[{}]", index), file);
  Parameter p;
  p.key = r.string("key").value_or("");
  if (p.key.empty()) throw InputError(r.where(), "missing key 'parameter.key' (the case key to vary)");
  p.name = r.string("name").value_or(p.key);
  p.tied = r.strings("tied");
  p.levels = r.numbers("levels");
  const std::vector<double> bounds = r.numbers("bounds");
  r.reject_unknown();
  if (!bounds.empty()) {
    if (bounds.size() != 2 || !(bounds[0] < bounds[1]))
      throw InputError(r.where(), "parameter '" + p.name + "': 'bounds' must be [lo, hi] with lo < hi");
    p.lo = bounds[0];
    p.hi = bounds[1];
  } else if (!p.levels.empty()) {
    p.lo = *std::min_element(p.levels.begin(), p.levels.end());
    p.hi = *std::max_element(p.levels.begin(), p.levels.end());
  } else {
    throw InputError(r.where(), "parameter '" + p.name + "' needs 'levels' or 'bounds'");
  }
  for (double v : p.levels)
    if (v < p.lo || v > p.hi) throw InputError(r.where(), fmt::format("parameter '{}': level {} is outside its bounds", p.name, v));
  check_physical_bounds(p, r.where());
  for (double v : p.levels) check_physical_bounds(Parameter{p.name, p.key, {}, {}, v, v}, r.where());
  return p;
}

DesignKind design_kind(const std::string& s, const SourceLocation& where) {
  if (s == "full_factorial") return DesignKind::full_factorial;
  if (s == "latin_hypercube") return DesignKind::latin_hypercube;
  if (s == "surrogate") return DesignKind::surrogate;
  if (s == "sequential") return DesignKind::sequential;
  throw InputError(where, "design.kind must be \"full_factorial\", \"latin_hypercube\", \"surrogate\" or \"sequential\", not \"" +
                              s + "\"");
}

Design read_design(const toml::table* t, const std::string& file) {
  Design d;
  if (!t) return d;
  TableReader r(*t, "design", file);
  d.kind = design_kind(r.string("kind").value_or("full_factorial"), r.where());
  d.points = r.integer("points", 0);
  d.seed = static_cast<std::uint64_t>(r.integer("seed", 1));
  d.initial_points = r.integer("initial_points", d.kind == DesignKind::sequential ? 6 : d.initial_points);
  d.budget = r.integer("budget", d.budget);
  if (d.kind == DesignKind::surrogate) {
    d.min_improvement = r.number("min_improvement", d.min_improvement);
    d.patience = r.integer("patience", d.patience);
  }
  if (d.kind == DesignKind::sequential) {
    d.batch = r.integer("batch", 0);
    d.stable_overlap = r.number("stable_overlap", d.stable_overlap);
    d.stable_sets = r.integer("stable_sets", d.stable_sets);
    d.screen_deg = r.number("screen_deg", 0.0);
    d.screen_rpm = r.number("screen_rpm");
    if (!(d.screen_deg >= 0.0)) throw InputError(r.where(), "design.screen_deg must be >= 0 (degrees; 0 = no screening)");
    if (d.screen_rpm && d.screen_deg == 0.0)
      throw InputError(r.where(), "design.screen_rpm is given but screen_deg is not: set screen_deg (degrees) to screen");
  }
  r.reject_unknown();
  if (d.kind == DesignKind::sequential) {
    if (d.initial_points < 2) throw InputError(r.where(), "design.initial_points must be >= 2 for a sequential design");
    if (d.budget < d.initial_points)
      throw InputError(r.where(), fmt::format("design.budget ({} parameter sets) is smaller than the start design "
                                              "(initial_points = {})", d.budget, d.initial_points));
    if (d.batch < 0 || d.stable_sets < 1 || !(d.stable_overlap > 0 && d.stable_overlap <= 1))
      throw InputError(r.where(), "design: batch >= 0, stable_sets >= 1 and 0 < stable_overlap <= 1 expected");
  }
  if (d.kind == DesignKind::latin_hypercube && d.points < 2)
    throw InputError(r.where(), "design.points (>= 2) is required for a latin_hypercube design");
  if (d.kind == DesignKind::surrogate && (d.budget < 1 || d.initial_points < 1 || d.initial_points > d.budget))
    throw InputError(r.where(), "surrogate design needs 1 <= initial_points <= budget");
  return d;
}

Synthetic read_synthetic(const toml::table* t, const std::string& file, const SourceLocation& parent) {
  if (!t) throw InputError(parent, "experiment.kind = \"synthetic\" needs an [experiment.synthetic] table");
  TableReader r(*t, "experiment.synthetic", file);
  Synthetic s;
  s.angle_formula = r.string("angle").value_or("");
  if (s.angle_formula.empty()) throw InputError(r.where(), "missing key 'experiment.synthetic.angle' (a formula)");
  s.noise_deg = r.number("noise_deg", 0.0);
  const std::vector<double> dur = r.numbers("duration_s");
  if (dur.size() == 1) s.duration_lo_s = s.duration_hi_s = dur[0];
  else if (dur.size() == 2) s.duration_lo_s = dur[0], s.duration_hi_s = dur[1];
  else if (!dur.empty()) throw InputError(r.where(), "experiment.synthetic.duration_s must be [seconds] or [lo, hi]");
  s.settle_s = r.number("settle_s", 0.0);
  s.fail_when = r.string("fail_when").value_or("");
  s.slipping_when = r.string("slipping_when").value_or("");
  r.reject_unknown();
  if (s.noise_deg < 0 || s.duration_lo_s < 0 || s.duration_hi_s < s.duration_lo_s || s.settle_s < 0)
    throw InputError(r.where(), "experiment.synthetic: noise and durations must be >= 0 and duration lo <= hi");
  return s;
}

Experiment read_experiment(const toml::table* t, const std::string& file, const SourceLocation& top) {
  Experiment e;
  if (!t) throw InputError(top, "missing table [experiment]");
  TableReader r(*t, "experiment", file);
  const std::string kind = r.string("kind").value_or("drum");
  if (kind == "drum") e.kind = ExperimentKind::drum;
  else if (kind == "synthetic") e.kind = ExperimentKind::synthetic;
  else throw InputError(r.where(), "experiment.kind must be \"drum\" or \"synthetic\", not \"" + kind + "\"");
  e.threads_per_run = r.integer("threads_per_run", 0);
  e.early_stop_stderr = r.number("early_stop_stderr_deg");
  e.reuse_beds = r.boolean("reuse_beds", true);
  e.speed_key = r.string("speed_key").value_or(e.speed_key);
  e.speed_ladder = r.boolean("speed_ladder", false);
  const toml::table* syn = r.subtable("synthetic");
  if (e.kind == ExperimentKind::synthetic) e.synthetic = read_synthetic(syn, file, r.where());
  else if (syn) throw InputError(r.where(*syn), "[experiment.synthetic] is only for experiment.kind = \"synthetic\"");
  r.reject_unknown();
  if (e.threads_per_run < 0) throw InputError(r.where(), "experiment.threads_per_run must be >= 0");
  if (e.early_stop_stderr && !(*e.early_stop_stderr > 0))
    throw InputError(r.where(), "experiment.early_stop_stderr_deg must be > 0");
  if (e.speed_ladder && e.kind == ExperimentKind::drum && e.speed_key != Experiment{}.speed_key)
    throw InputError(r.where(), fmt::format("experiment.speed_ladder steps the drum up through {} and {}; it cannot with "
                                            "speed_key = \"{}\" (leave speed_ladder off)",
                                            Experiment{}.speed_key, ladder_key, e.speed_key));
  return e;
}

Condition read_condition(const toml::table& t, const std::string& file, std::size_t index) {
  TableReader r(t, fmt::format("condition[{}]", index), file);
  Condition c;
  c.rpm = r.number(r.require("rpm"), "rpm");
  const std::optional<std::string> photos = r.string("photos"), video = r.string("video");
  if (photos || video) {  // the angle comes from the frames (photo_condition.hpp)
    if (photos && video) throw InputError(r.where(), "a condition takes 'photos' or 'video', not both");
    if (r.get("angle_deg") || r.get("uncertainty_deg"))
      throw InputError(r.where(), "a condition with photos takes its angle_deg and uncertainty_deg from them: give neither");
    c.photos = PhotoSource{photos.value_or(""), video.value_or(""), r.number(r.require("photo_systematic_deg"), "photo_systematic_deg"), 0.0, {}};
    if (!(c.photos->systematic_deg >= 0)) throw InputError(r.where(), "condition photo_systematic_deg must be >= 0");
  } else {
    c.angle_deg = r.number(r.require("angle_deg"), "angle_deg");
    c.uncertainty_deg = r.number("uncertainty_deg");
  }
  c.weight = r.number("weight", 1.0);
  struct Extra {
    const char* value_key;
    const char* u_key;
    int observable;
  };
  for (const auto& [value_key, u_key, observable] :
       {Extra{"upper_angle_deg", "upper_uncertainty_deg", observable_upper_angle},
        Extra{"lower_angle_deg", "lower_uncertainty_deg", observable_lower_angle},
        Extra{"curvature", "curvature_uncertainty", observable_curvature},
        Extra{"first_avalanche_angle_deg", "first_avalanche_uncertainty_deg", observable_first_avalanche}}) {
    const std::optional<double> v = r.number(value_key), u = r.number(u_key);
    if (!v && !u) continue;
    if (!v || !u || !(*u > 0))
      throw InputError(r.where(), fmt::format("condition: '{}' needs '{}' (> 0) beside it", value_key, u_key));
    c.extra.push_back({observable, *v, *u});
  }
  r.reject_unknown();
  if (!(c.rpm > 0)) throw InputError(r.where(), "condition rpm must be > 0");
  if (c.uncertainty_deg && !(*c.uncertainty_deg > 0)) throw InputError(r.where(), "condition uncertainty_deg must be > 0");
  if (!(c.weight >= 0)) throw InputError(r.where(), "condition weight must be >= 0");
  return c;
}

AnswerSettings read_answer(const toml::table* t, const std::string& file) {
  AnswerSettings a;
  if (!t) return a;
  TableReader r(*t, "answer", file);
  a.coverage_sigma = r.number("coverage_sigma", a.coverage_sigma);
  a.region_grid = r.integer("region_grid", a.region_grid);
  a.acceptable_region = r.boolean("acceptable_region", true);
  r.reject_unknown();
  if (!(a.coverage_sigma > 0) || a.region_grid < 2) throw InputError(r.where(), "answer: coverage_sigma > 0 and region_grid >= 2 expected");
  return a;
}

template <typename F>
auto read_array_of_tables(TableReader& r, const std::string& key, F&& read) {
  std::vector<decltype(read(std::declval<const toml::table&>(), std::size_t{}))> out;
  const toml::node* n = r.get(key);
  if (!n) return out;
  const toml::array* a = n->as_array();
  if (!a || !a->is_array_of_tables()) throw InputError(r.where(*n), "'" + key + "' must be written as [[" + key + "]] tables");
  for (const toml::node& e : *a) out.push_back(read(*e.as_table(), out.size()));
  return out;
}

void check_whole(const CampaignSpec& s, const SourceLocation& top) {
  if (s.parameters.empty()) throw InputError(top, "a campaign needs at least one [[parameter]]");
  if (s.conditions.empty()) throw InputError(top, "a campaign needs at least one [[condition]] (a drum speed)");
  std::set<std::string> names, keys;
  for (const Parameter& p : s.parameters) {
    if (!names.insert(p.name).second) throw InputError(top, "parameter name '" + p.name + "' appears twice");
    for (const std::string& k : p.tied) if (!keys.insert(k).second) throw InputError(top, "case key '" + k + "' is set twice");
    if (!keys.insert(p.key).second) throw InputError(top, "case key '" + p.key + "' is set twice");
    if (p.key == s.experiment.speed_key) throw InputError(top, "the drum speed is a condition ([[condition]] rpm), not a parameter");
    if (s.design.kind == DesignKind::full_factorial && p.levels.empty())
      throw InputError(top, "parameter '" + p.name + "' needs 'levels' for a full_factorial design");
  }
  std::set<double> speeds;
  for (const Condition& c : s.conditions) {
    if (!speeds.insert(c.rpm).second) throw InputError(top, fmt::format("condition rpm {} appears twice", c.rpm));
    const bool needs_u = s.answer.acceptable_region || s.design.kind == DesignKind::surrogate ||
                         s.design.kind == DesignKind::sequential;
    if (needs_u && !c.uncertainty_deg)
      throw InputError(top, fmt::format("condition rpm {}: uncertainty_deg is required (the acceptable region and the "
                                        "weighted objective need it; set [answer] acceptable_region = false to do without)", c.rpm));
  }
  if (s.experiment.kind == ExperimentKind::synthetic) {
    for (const Condition& c : s.conditions)
      for (const ExtraObservable& e : c.extra)
        if (e.observable == observable_curvature || e.observable == observable_first_avalanche)
          throw InputError(top, fmt::format("condition rpm {}: a synthetic experiment gives no {} (only the angle and its "
                                            "upper and lower angles); measure it with experiment.kind = \"drum\"",
                                            c.rpm, observable_names()[static_cast<std::size_t>(e.observable)]));
    std::vector<std::string> vars = s.parameter_names();
    vars.push_back("rpm");
    Expression check(s.experiment.synthetic.angle_formula, vars);
    if (!s.experiment.synthetic.fail_when.empty()) Expression fail(s.experiment.synthetic.fail_when, vars);
    if (!s.experiment.synthetic.slipping_when.empty()) Expression slip(s.experiment.synthetic.slipping_when, vars);
  } else if (!s.base_case) {
    throw InputError(top, "a drum campaign needs campaign.base_case (the case file to vary)");
  }
}

}  // namespace

const std::vector<std::string>& observable_names() {
  static const std::vector<std::string> names = {"angle", "upper_angle", "lower_angle", "curvature", "first_avalanche_angle"};
  return names;
}

const std::vector<std::string>& observable_units() {
  static const std::vector<std::string> units = {"deg", "deg", "deg", "", "deg"};
  return units;
}

std::vector<std::string> CampaignSpec::parameter_names() const {
  std::vector<std::string> out;
  for (const Parameter& p : parameters) out.push_back(p.name);
  return out;
}

std::vector<std::pair<double, double>> CampaignSpec::bounds() const {
  std::vector<std::pair<double, double>> out;
  for (const Parameter& p : parameters) out.emplace_back(p.lo, p.hi);
  return out;
}

std::string to_string(DesignKind kind) {
  switch (kind) {
    case DesignKind::full_factorial: return "full_factorial";
    case DesignKind::latin_hypercube: return "latin_hypercube";
    case DesignKind::surrogate: return "surrogate";
    case DesignKind::sequential: return "sequential";
  }
  return "?";
}

CampaignSpec load_campaign(const std::filesystem::path& file) {
  const std::string fname = file.string();
  toml::table root;
  try {
    root = toml::parse_file(fname);
  } catch (const toml::parse_error& e) {
    throw InputError({fname, static_cast<int>(e.source().begin.line), static_cast<int>(e.source().begin.column)},
                     std::string(e.description()));
  }
  TableReader top(root, "", fname);
  CampaignSpec s;
  s.file = file;
  const toml::table* camp = top.subtable("campaign");
  if (!camp) throw InputError({fname, 1, 0}, "missing table [campaign]");
  {
    TableReader r(*camp, "campaign", fname);
    s.name = r.string("name").value_or(file.stem().string());
    if (auto bc = r.string("base_case")) s.base_case = file.parent_path() / *bc;
    s.seed = static_cast<std::uint64_t>(r.integer("seed", 1));
    r.reject_unknown();
  }
  s.experiment = read_experiment(top.subtable("experiment"), fname, top.where(*camp));
  s.parameters = read_array_of_tables(top, "parameter", [&](const toml::table& t, std::size_t i) { return read_parameter(t, fname, i); });
  s.design = read_design(top.subtable("design"), fname);
  s.conditions = read_array_of_tables(top, "condition", [&](const toml::table& t, std::size_t i) {
    Condition c = read_condition(t, fname, i);
    if (c.photos) measure_condition_photos(c, file.parent_path(), {fname, static_cast<int>(t.source().begin.line), 0});
    return c;
  });
  s.answer = read_answer(top.subtable("answer"), fname);
  top.reject_unknown();
  check_whole(s, {fname, 1, 0});
  if (s.design.screen_deg > 0.0) {
    const SourceLocation at = top.subtable("design") ? top.where(*top.subtable("design")) : SourceLocation{fname, 1, 0};
    std::vector<double> speeds;
    for (const Condition& c : s.conditions) speeds.push_back(c.rpm);
    std::sort(speeds.begin(), speeds.end());
    if (!s.design.screen_rpm) s.design.screen_rpm = speeds[(speeds.size() - 1) / 2];
    if (std::find(speeds.begin(), speeds.end(), *s.design.screen_rpm) == speeds.end())
      throw InputError(at, fmt::format("design.screen_rpm = {} is none of the conditions' speeds ({})", *s.design.screen_rpm,
                                       fmt::join(speeds, ", ")));
    if (speeds.size() < 2) throw InputError(at, "design.screen_deg needs at least two conditions (one to screen with)");
    if (s.experiment.speed_ladder)
      throw InputError(at, "design.screen_deg runs the screening speed alone first; it cannot with experiment.speed_ladder");
  }
  return s;
}

namespace {

std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;  // FNV-1a 64-bit offset basis
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;  // FNV prime
  }
  return h;
}

std::string file_content(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) throw Error("cannot read base case '" + p.string() + "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

std::string definition_hash(const CampaignSpec& s) {
  nlohmann::json j;
  j["experiment"] = {{"kind", s.experiment.kind == ExperimentKind::drum ? "drum" : "synthetic"},
                     {"reuse_beds", s.experiment.reuse_beds},
                     {"early_stop", s.experiment.early_stop_stderr.value_or(0.0)},
                     {"speed_key", s.experiment.speed_key}};
  // (only when on, so that the campaigns stored before the ladder existed resume)
  if (s.experiment.speed_ladder) j["experiment"]["speed_ladder"] = true;
  if (s.experiment.kind == ExperimentKind::synthetic) {
    const Synthetic& y = s.experiment.synthetic;
    j["synthetic"] = {y.angle_formula, y.noise_deg, y.duration_lo_s, y.duration_hi_s, y.settle_s, y.fail_when, s.seed};
    if (!y.slipping_when.empty()) j["synthetic"].push_back(y.slipping_when);
  }
  if (s.base_case) j["base_case"] = fmt::format("{:016x}", fnv1a(file_content(*s.base_case)));
  const Design& d = s.design;
  if (d.kind == DesignKind::sequential) {
    // A sequential campaign's runs stay valid simulations whatever the bounds, budget,
    // stopping rule or measurements: those may change between sessions (a larger budget,
    // a narrower box, new measurements) and --resume continues with the stored runs.
    for (const Parameter& p : s.parameters) j["parameters"].push_back({p.name, p.key, p.tied});
    j["design"] = {to_string(d.kind), d.seed};
    for (const Condition& c : s.conditions) j["speeds"].push_back(c.rpm);
    return fmt::format("{:016x}", fnv1a(j.dump()));
  }
  for (const Parameter& p : s.parameters) j["parameters"].push_back({p.name, p.key, p.tied, p.levels, p.lo, p.hi});
  j["design"] = {to_string(d.kind), d.points, d.seed, d.initial_points, d.budget, d.min_improvement, d.patience};
  for (const Condition& c : s.conditions) {
    j["speeds"].push_back(c.rpm);
    if (d.kind == DesignKind::surrogate) j["measured"].push_back({c.angle_deg, c.uncertainty_deg.value_or(0.0), c.weight});
  }
  return fmt::format("{:016x}", fnv1a(j.dump()));
}

}  // namespace grancal::campaign
