// `grancal analyze PATH...`: measures the rotating drum's flow (angle, regime, features)
// from a grancal run folder, a .pvd or .vtp, or LIGGGHTS `dump custom` files. A run folder
// is measured from its own angle series (angle.csv, every snapshot the run measured), so
// analyze and the run's summary.json agree; --frames measures its VTK frames instead.
// The drum comes from --case CASE.toml, from the case.toml of a run folder, or from
// --center, --axis, --radius and --depth.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <optional>

#include "grancal/spec/case.hpp"
#include <string>
#include <vector>

#include "commands.hpp"
#include "grancal/analysis/angle.hpp"
#include "grancal/analysis/flow_analyzer.hpp"
#include "grancal/analysis/flow_output.hpp"
#include "grancal/core/constants.hpp"
#include "grancal/analysis/image.hpp"
#include "grancal/core/atomic_file.hpp"
#include "grancal/core/error.hpp"
#include "grancal/core/log.hpp"
#include "grancal/io/liggghts_dump.hpp"
#include "grancal/io/vtk.hpp"

namespace grancal::cli {

namespace {

namespace fs = std::filesystem;

struct AnalyzeOptions {
  std::vector<std::string> paths;
  std::string center = "0,0,0", axis = "y", png, colour_by = "speed", case_file, series;
  double radius = 0, depth = 0, rpm = 0, dt = 0, exclude_wall_fraction = 0.15, from_time = 0, front_layer = 0;
  bool from_time_given = false, frames = false;
  bool json = false;
  bool png_bare = false;  // --png without the fitted line (a picture to measure with `grancal photo`)
};

Vec3 parse_center(const std::string& text) {
  Vec3 c;
  char comma1 = 0, comma2 = 0;
  int consumed = 0;
  if (std::sscanf(text.c_str(), "%lf %c %lf %c %lf%n", &c.x, &comma1, &c.y, &comma2, &c.z, &consumed) != 5 ||
      comma1 != ',' || comma2 != ',' || static_cast<std::size_t>(consumed) != text.size()) {
    throw ParameterError("--center", "'" + text + "' is not X,Y,Z (three numbers in metres)");
  }
  return c;
}

Vec3 parse_axis(const std::string& a) {
  if (a == "x") return {1, 0, 0};
  if (a == "y") return {0, 1, 0};
  if (a == "z") return {0, 0, 1};
  throw ParameterError("--axis", "'" + a + "' is not one of x, y, z");
}

// '*' and '?' wildcards over a whole file name.
bool wildcard_match(const std::string& pattern, const std::string& name) {
  std::size_t p = 0, n = 0, star = std::string::npos, mark = 0;
  while (n < name.size()) {
    if (p < pattern.size() && (pattern[p] == '?' || pattern[p] == name[n])) {
      ++p, ++n;
    } else if (p < pattern.size() && pattern[p] == '*') {
      star = p++, mark = n;
    } else if (star != std::string::npos) {
      p = star + 1, n = ++mark;
    } else {
      return false;
    }
  }
  while (p < pattern.size() && pattern[p] == '*') ++p;
  return p == pattern.size();
}

std::vector<fs::path> expand(const std::string& arg) {
  const fs::path p(arg);
  const std::string name = p.filename().string();
  if (name.find_first_of("*?") == std::string::npos) {
    if (!fs::exists(p)) throw Error("'" + arg + "' does not exist");
    return {p};
  }
  const fs::path dir = p.parent_path().empty() ? fs::path(".") : p.parent_path();
  std::vector<fs::path> out;
  if (fs::is_directory(dir)) {
    for (const auto& e : fs::directory_iterator(dir)) {
      if (e.is_regular_file() && wildcard_match(name, e.path().filename().string())) out.push_back(e.path());
    }
  }
  if (out.empty()) throw Error("the pattern '" + arg + "' matches no file");
  std::sort(out.begin(), out.end());
  return out;
}

fs::path pvd_in_folder(const fs::path& dir) {
  std::vector<fs::path> found;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().extension() == ".pvd") found.push_back(e.path());
  }
  if (found.empty()) {
    throw Error(fmt::format("run folder '{}' holds neither an angle series (angle.csv) nor VTK frames (a .pvd collection): "
                            "a run writes angle.csv when output.angle_interval_s > 0 and vtk/ with run.pvd when "
                            "output.vtk_interval_s > 0 (a --settle-only run writes neither; run the rotation from its bed "
                            "with --from-bed)",
                            dir.string()));
  }
  if (found.size() != 1) {
    throw Error(fmt::format("run folder '{}' must hold exactly one .pvd collection, it holds {}", dir.string(), found.size()));
  }
  return found.front();
}

// The particle datasets of a collection: group "particles" if present, else part 0.
std::vector<fs::path> particle_files(const fs::path& pvd) {
  const auto entries = io::read_pvd(pvd);
  const bool grouped = std::any_of(entries.begin(), entries.end(), [](const io::PvdEntry& e) { return e.group == "particles"; });
  std::vector<std::pair<double, fs::path>> chosen;
  for (const auto& e : entries) {
    if (grouped ? e.group == "particles" : e.part == 0) chosen.emplace_back(e.time, e.file);
  }
  if (chosen.empty()) throw Error("'" + pvd.string() + "' lists no particle dataset");
  std::stable_sort(chosen.begin(), chosen.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<fs::path> files;
  for (auto& c : chosen) files.push_back(c.second);
  return files;
}

// The case file that describes the drum: --case, or the case.toml of a single run folder.
std::string case_file_of(const AnalyzeOptions& o) {
  if (!o.case_file.empty()) return o.case_file;
  if (o.radius > 0 || o.paths.size() != 1) return {};
  const fs::path folder_case = fs::path(o.paths.front()) / "case.toml";
  return fs::is_directory(o.paths.front()) && fs::exists(folder_case) ? folder_case.string() : std::string();
}

analysis::DrumGeometry geometry_from(const AnalyzeOptions& o) {
  if (const std::string file = case_file_of(o); !file.empty()) {
    const spec::CaseSpec c = spec::load_case(file);
    analysis::DrumGeometry g;
    g.center = c.drum.center_m;
    g.axis = parse_axis(std::string(spec::to_string(c.drum.axis)));
    g.radius = c.drum.radius_m();
    g.depth = c.drum.depth_m;
    g.gravity_direction = normalized(c.gravity.acceleration_m_s2);
    return g;
  }
  if (!(o.radius > 0)) throw ParameterError("--radius", "the drum radius (m, > 0) is required without --case");
  analysis::DrumGeometry g;
  g.center = parse_center(o.center);
  g.axis = parse_axis(o.axis);
  g.radius = o.radius;
  g.depth = o.depth;
  return g;
}

// What the measurement was made from, and the time range of the whole input.
struct Source {
  std::string kind;  // "angle series" or "snapshots"
  std::string path;
  std::size_t count = 0;  // samples or snapshots in the input, before --from-time
  double t_first = NAN, t_last = NAN;
  std::optional<io::Snapshot> last;  // the last snapshot used (for --png)
  void saw(double t) {
    ++count;
    t_first = std::isnan(t_first) ? t : std::min(t_first, t);
    t_last = std::isnan(t_last) ? t : std::max(t_last, t);
  }
  std::string describe() const {
    return fmt::format("{} {} ({} {} from t = {:.4g} to {:.4g} s)", kind, path, count, kind == "angle series" ? "samples" : "snapshots",
                       t_first, t_last);
  }
};

bool before_window(const AnalyzeOptions& o, double t) { return o.from_time_given && t < o.from_time - 1e-9; }

// The last VTK frame of a run folder, when it has one (for --png from an angle series).
std::optional<io::Snapshot> last_frame(const fs::path& dir) {
  for (const auto& e : fs::directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().extension() == ".pvd") {
      const auto files = particle_files(e.path());
      if (!files.empty()) return io::read_snapshot_vtp(files.back());
    }
  }
  return std::nullopt;
}

// Feeds every snapshot of the inputs to the analyzer (or the run folder's angle series).
Source feed(const AnalyzeOptions& o, analysis::FlowAnalyzer& analyzer) {
  std::vector<fs::path> inputs;
  for (const auto& a : o.paths) {
    for (auto& p : expand(a)) inputs.push_back(p);
  }
  Source src;
  src.kind = "snapshots";
  if (inputs.size() == 1 && fs::is_directory(inputs[0]) && !o.frames && !(o.front_layer > 0) && fs::exists(inputs[0] / "angle.csv")) {
    src.kind = "angle series";
    src.path = (inputs[0] / "angle.csv").string();
    std::vector<analysis::FlowSample> kept;
    for (const auto& sample : analysis::read_flow_series(src.path)) {
      src.saw(sample.time);
      if (!before_window(o, sample.time)) kept.push_back(sample);
    }
    analyzer.restore(kept);
    if (!o.png.empty()) src.last = last_frame(inputs[0]);
    return src;
  }
  auto add = [&](io::Snapshot s, const std::string& source) {
    src.saw(s.time);
    if (before_window(o, s.time)) return;  // before the analysed window (1 ns: step * dt round-off)
    try {
      analyzer.add(s);
    } catch (const InputError&) {
      throw;
    } catch (const Error& e) {
      throw Error(source + ": " + e.what());
    }
    src.last = std::move(s);
  };
  if (inputs.size() == 1 && (fs::is_directory(inputs[0]) || inputs[0].extension() == ".pvd")) {
    const fs::path pvd = fs::is_directory(inputs[0]) ? pvd_in_folder(inputs[0]) : inputs[0];
    src.path = pvd.string();
    for (const auto& f : particle_files(pvd)) add(io::read_snapshot_vtp(f), f.string());
    return src;
  }
  src.path = inputs.size() == 1 ? inputs[0].string() : fmt::format("{} files", inputs.size());
  const bool all_vtp = std::all_of(inputs.begin(), inputs.end(), [](const fs::path& p) { return p.extension() == ".vtp"; });
  if (all_vtp) {
    std::vector<io::Snapshot> snaps;
    for (const auto& f : inputs) snaps.push_back(io::read_snapshot_vtp(f));
    std::stable_sort(snaps.begin(), snaps.end(), [](const auto& a, const auto& b) { return a.time < b.time; });
    for (auto& s : snaps) add(std::move(s), "snapshot");
    return src;
  }
  double dt = o.dt;
  if (!(dt > 0)) {
    log::warn("no --dt given for LIGGGHTS dumps: times are reported in timesteps");
    dt = 1.0;
  }
  src.kind = "snapshots";
  for (auto& s : io::read_liggghts_dumps(inputs, dt)) {
    const double t = s.time;
    add(std::move(s), fmt::format("dump at t = {}", t));
  }
  return src;
}

// Numbers of the command line checked before use: finite and in range.
void check_numbers(const AnalyzeOptions& o) {
  const std::pair<const char*, double> non_negative[] = {{"--radius", o.radius}, {"--depth", o.depth}, {"--rpm", o.rpm},
                                                         {"--dt", o.dt}, {"--from-time", o.from_time},
                                                         {"--front-layer", o.front_layer}};
  for (const auto& [name, v] : non_negative)
    if (!std::isfinite(v) || v < 0.0) throw ParameterError(name, v, "a finite value >= 0 (0 or absent: not given)");
  if (!analysis::valid_exclude_wall_fraction(o.exclude_wall_fraction))  // measure_angle's range, before any file is read
    throw ParameterError("--exclude-wall-fraction", o.exclude_wall_fraction, "a share in [0, 0.45] at each wall");
}

void run_analyze(const AnalyzeOptions& o) {
  check_numbers(o);
  analysis::FlowSettings cfg;
  cfg.rpm = o.rpm;
  if (const std::string file = case_file_of(o); !file.empty() && !(o.rpm > 0)) cfg.rpm = spec::load_case(file).rotation.speed_rpm;
  cfg.angle.exclude_wall_fraction = o.exclude_wall_fraction;
  cfg.surface.front_layer_diameters = o.front_layer;
  if (o.from_time_given) cfg.headline.from_s = o.from_time;
  analysis::FlowAnalyzer analyzer(geometry_from(o), cfg);
  const Source src = feed(o, analyzer);
  if (analyzer.samples().empty()) {
    if (src.count == 0) throw Error(fmt::format("{}: no sample to analyse", src.path));
    throw ParameterError("--from-time", fmt::format("no sample at or after t = {} s: the {} ends at t = {:.4g} s ({} from t = "
                                                    "{:.4g} s); give a time in that range",
                                                    o.from_time, src.kind, src.t_last, src.count, src.t_first));
  }
  const analysis::FlowSummary s = analyzer.summary();
  const std::string high_side = analysis::direction_name(analyzer.frame().horizontal() * s.high_side);
  if (s.headline.rule == analysis::WindowRule::insufficient_data) log::warn("{}", s.headline.note);
  else if (!s.headline.steady) log::warn("the angle did not test steady: {}", s.headline.note);
  if (!o.png.empty()) {
    if (!src.last) throw Error("--png: " + src.path + " holds no snapshot to draw (the run folder has no VTK frames)");
    analysis::ImageSettings img;
    img.colour_by = o.colour_by == "type" ? analysis::ColourBy::type : analysis::ColourBy::speed;
    if (cfg.rpm > 0) img.labels.rpm = cfg.rpm;
    const std::string case_file = case_file_of(o);
    img.labels.title = case_file.empty() ? fs::path(o.paths.front()).filename().string() : spec::load_case(case_file).info.name;
    img.labels.rotation_sense = s.features.snapshot.rotation_sense;  // as most of the window's samples show it
    // the surface of the snapshot drawn (the last one), measured afresh when the samples came from angle.csv
    analysis::FlowAnalyzer one(geometry_from(o), cfg);
    const analysis::FlowSample& drawn = one.add(*src.last);
    img.labels.angle_text = fmt::format("line-fit angle of this snapshot {:.2f}{}; {}", drawn.angle.angle_deg, io::degree_sign,
                                        fmt::format("headline {:.2f} {} {:.2f}{}", s.headline.stats.mean, io::plus_minus_sign,
                                                    s.headline.stats.stderr_mean, io::degree_sign));
    // with --front-layer the picture shows the layer measured, as a camera would see it alone
    std::optional<io::Snapshot> layer;
    if (o.front_layer > 0) layer = analysis::front_layer_of(*src.last, analyzer.frame(), o.front_layer);
    const io::Snapshot& shown = layer ? *layer : *src.last;
    analysis::write_cross_section_png(o.png, shown, analyzer.frame(), o.png_bare ? nullptr : &drawn.angle, img);
  }
  if (!o.series.empty()) analysis::write_flow_series(o.series, analyzer.samples());
  if (o.json) {
    nlohmann::json j;
    j["schema_version"] = output_schema_version;
    j["source"] = {{"kind", src.kind}, {"path", src.path}, {"count", src.count}};
    if (o.front_layer > 0) j["source"]["front_layer_diameters"] = o.front_layer;
    j.update(analysis::measurement_json(s, high_side));
    fmt::print("{}\n", j.dump(2));
  } else {
    const std::string layer =
        o.front_layer > 0 ? fmt::format(", their front layer only ({:g} diameters from the front end wall)", o.front_layer) : "";
    fmt::print("measured from the {}{}\n{}", src.describe(), layer, analysis::measurement_text(s, high_side));
  }
}

}  // namespace

void add_analyze_command(CLI::App& app) {
  auto opts = std::make_shared<AnalyzeOptions>();
  CLI::App* cmd = app.add_subcommand("analyze", "Measure a rotating drum's flow: angle of repose, regime, features");
  cmd->add_option("PATH", opts->paths,
                  "run folder (with one .pvd), .pvd, .vtp files, or LIGGGHTS dump custom files / glob patterns")
      ->required();
  cmd->add_option("--center", opts->center, "drum centre X,Y,Z in m")->default_str("0,0,0");
  cmd->add_option("--axis", opts->axis, "drum axis: x, y or z")->check(CLI::IsMember({"x", "y", "z"}))->default_str("y");
  cmd->add_option("--case", opts->case_file, "take the drum (and speed) from this case file (a run folder's case.toml is used by default)");
  cmd->add_option("--radius", opts->radius, "drum radius in m (required without --case)");
  cmd->add_option("--depth", opts->depth, "drum length along the axis in m (default: from the particles)");
  cmd->add_option("--rpm", opts->rpm, "drum speed in rev/min (Froude number, wall slip, regime)");
  cmd->add_option("--dt", opts->dt, "LIGGGHTS timestep in s (dump time = step * dt)");
  cmd->add_option("--exclude-wall-fraction", opts->exclude_wall_fraction,
                  "share of the surface's chord (where its fitted line meets the drum) left out of the fit at each wall")
      ->default_str("0.15");
  CLI::Option* png = cmd->add_option("--png", opts->png, "write a cross-section image of the last snapshot");
  cmd->add_flag("--png-bare", opts->png_bare,
                "draw no fitted line into the --png picture (the angle stays in the caption below the drum): a "
                "picture of the bed to measure with `grancal photo`, with no answer drawn into it")
      ->needs(png);
  cmd->add_option("--colour-by", opts->colour_by, "image colours: speed or type")->check(CLI::IsMember({"speed", "type"}));
  cmd->add_flag("--json", opts->json, "print JSON instead of text");
  cmd->add_option("--series", opts->series, "write the measurement of every sample to this CSV file (angle.csv's columns)");
  cmd->add_option("--from-time", opts->from_time,
                  "average every sample at or after this time in s instead of the headline window rule "
                  "(docs/MEASUREMENT.md)")
      ->check(CLI::NonNegativeNumber)
      ->each([opts](const std::string&) { opts->from_time_given = true; });
  cmd->add_flag("--frames", opts->frames, "measure a run folder's VTK frames, not its angle series (angle.csv)");
  cmd->add_option("--front-layer", opts->front_layer,
                  "measure only the particles within this many diameters of the front end wall (-axis: the side "
                  "snapshot.png and a camera through the front plate look from; a photo sees the grains' top over the "
                  "whole depth, which a depth above the drum's length, e.g. 100, measures: docs/PHOTOS.md); "
                  "measures snapshots (a run folder's VTK frames); --png then draws that layer alone");
  cmd->callback([opts] { run_analyze(*opts); });
}

}  // namespace grancal::cli
