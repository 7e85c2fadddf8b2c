// grancal run: one rotating-drum experiment from a case file.
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fmt/format.h>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "grancal/core/atomic_file.hpp"
#include "grancal/core/error.hpp"
#include "grancal/drum/dry_run.hpp"
#include "grancal/core/run_failed.hpp"
#include "grancal/core/log.hpp"
#include "grancal/drum/run.hpp"
#include "grancal/report/run_page.hpp"
#include "grancal/spec/case.hpp"

namespace grancal::cli {
namespace {

struct RunCommandOptions {
  std::string case_file;
  std::vector<std::string> overrides;
  std::string out = "out";
  std::string from_bed;
  std::string resume;
  int threads = 0;
  bool settle_only = false;
  double early_stop = 0.0;
  double checkpoint_every = 300.0;
  bool quiet = false;
  bool dry_run = false;
  bool force = false;
};

void print_estimate(const drum::DrumSetup& setup, const drum::RunEstimate& e) {
  std::printf("%s", fmt::format("dry run of {} (nothing simulated, nothing written):\n"
                                "  particles: {} placed, {} rotating; dt {:.3g} s\n"
                                "  settle: at most {:.4g} steps ({:.3g} s cap); rotation: {:.4g} steps ({:.4g} s)\n"
                                "  work: at most {:.4g} particle-steps\n"
                                "  engine rate measured on {} ({} threads): {:.3g} particle-steps/s\n"
                                "  estimated wall time: {:.0f} s ({:.1f} min) with settling to its cap (it usually ends "
                                "earlier) and the full rotation (an early stop ends it earlier)\n",
                                setup.spec.info.name, e.placed, e.rotating, setup.timestep.dt, e.settle_steps,
                                setup.spec.settling.max_time_s, e.rotate_steps, setup.rotation_time, e.particle_steps,
                                fmt::format("this case's fill after a fall of 0.06 s ({:.1f} s; {:.2f} contacts per particle)",
                                            e.fall_wall_s, e.contacts_per_particle),
                                e.threads, e.rate, e.wall_s, e.wall_s / 60.0).c_str());
}

// Refuses flags that contradict each other or would be ignored.
void check_options(const RunCommandOptions& o) {
  if (o.threads < 0) throw Error(fmt::format("--threads {}: expected 0 (all cores) or a positive count", o.threads));
  if (!std::isfinite(o.early_stop) || o.early_stop < 0.0)
    throw Error(fmt::format("--early-stop-stderr {}: expected a standard error in degrees > 0", o.early_stop));
  if (!std::isfinite(o.checkpoint_every) || o.checkpoint_every < 0.0)
    throw Error(fmt::format("--checkpoint-every {}: expected wall seconds >= 0 (0 = only on Ctrl-C)", o.checkpoint_every));
  if (o.settle_only && !o.from_bed.empty())
    throw Error("--settle-only and --from-bed together: a run from a bed does not settle; drop one of them");
  if (!o.resume.empty()) {
    if (!o.from_bed.empty()) throw Error("--from-bed with --resume: the checkpoint holds the bed; drop --from-bed");
    if (o.settle_only) throw Error("--settle-only with --resume: a resumed run continues what it was doing; drop --settle-only");
    if (!o.overrides.empty() && o.case_file.empty())
      throw Error("--set with --resume: the run continues the case in its folder (" +
                  (std::filesystem::path(o.resume) / "case.toml").string() + "); overrides would be ignored, drop them");
    if (o.force) throw Error("--force with --resume: --resume keeps the folder; --force would clear it");
  }
}

// The outputs a run writes into its folder (drum/outputs.hpp), besides the ones others may
// add under the same names.
const char* const run_files[] = {"case.toml",     "summary.json", "series.csv",  "run.pvd",   "particles.pvd",
                                 "walls.pvd",     "paraview.py",  "checkpoint.bin", "settled_bed.bin", "snapshot.png",
                                 "angle.csv",     "angle.png"};
const char* const run_folders[] = {"vtk", "frames"};

// The run outputs found in dir, by name.
std::vector<std::string> run_outputs_in(const std::filesystem::path& dir) {
  std::vector<std::string> found;
  std::error_code ec;
  for (const char* f : run_files)
    if (std::filesystem::exists(dir / f, ec)) found.emplace_back(f);
  for (const char* f : run_folders)
    if (std::filesystem::exists(dir / f, ec)) found.push_back(std::string(f) + "/");
  return found;
}

void clear_run_outputs(const std::filesystem::path& dir) {
  for (const char* f : run_files) std::filesystem::remove(dir / f);
  for (const char* f : run_folders) std::filesystem::remove_all(dir / f);
}

// A fresh run goes into a folder that holds no run; --force clears the old outputs first
// (so no stale frame stays beside the new ones). Returns whether the folder was created.
bool prepare_run_folder(const std::filesystem::path& dir, bool force) {
  std::error_code ec;
  if (std::filesystem::exists(dir, ec) && !std::filesystem::is_directory(dir, ec))
    throw Error("--out " + dir.string() + ": is a file, not a folder");
  const std::vector<std::string> found = run_outputs_in(dir);
  if (!found.empty()) {
    std::string list;
    for (const std::string& f : found) list += (list.empty() ? "" : ", ") + f;
    const bool interrupted = std::filesystem::exists(dir / "checkpoint.bin", ec);
    if (!force)
      throw Error(fmt::format("--out {} holds {} ({}); {}choose another --out, or add --force to delete its outputs and "
                              "run again",
                              dir.string(), interrupted ? "an interrupted run" : "a run", list,
                              interrupted ? "continue it with --resume " + dir.string() + ", " : ""));
    clear_run_outputs(dir);
    log::warn("--force: deleted the outputs of the earlier run in {} ({})", dir.string(), list);
  }
  if (std::filesystem::exists(dir, ec)) return false;
  std::filesystem::create_directories(dir);
  return true;
}

extern "C" void on_interrupt(int) { drum::request_stop(); }

void print_summary(const std::filesystem::path& path) {
  std::ifstream in(path);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  if (j.is_discarded() || !j.is_object()) throw Error(path.string() + ": the run's summary could not be read back");
  std::printf("%s", fmt::format("\nsummary ({}):\n  particles {} (lost {}), fill fraction {:.3f}\n"
                                "  dt {:.3g} s = {:.1f}% of Rayleigh, {:.1f} steps per contact\n"
                                "  simulated {:.3f} s of rotation in {:.1f} s wall, {:.3g} particle-steps/s\n"
                                "  {} rpm: Froude {:.3g}, critical speed {:.1f} rpm\n",
                                path.string(), j.value("particles", 0), j.value("lost_particles", 0),
                                j.value("fill_fraction", 0.0), j.value("dt_s", 0.0), 100.0 * j.value("dt_over_rayleigh", 0.0),
                                j.value("steps_per_contact", 0.0), j.value("simulated_s", 0.0), j.value("wall_s", 0.0),
                                j.value("particle_steps_per_s", 0.0), j.value("rpm", 0.0), j.value("froude", 0.0),
                                j.value("critical_rpm", 0.0)).c_str());
  if (j.contains("angle_deg") && j["angle_deg"].is_object()) {
    // the names and the order of analysis::headline_line (flow_output.cpp)
    const auto& a = j["angle_deg"];
    const auto& w = j["window"];
    const std::string rule = w.value("rule", std::string("?"));
    const std::string state = rule == "insufficient_data" ? "INSUFFICIENT DATA" : j.value("steady", false) ? "steady" : "NOT steady";
    auto number = [](const nlohmann::json& v) { return v.is_number() ? v.get<double>() : NAN; };
    std::printf("%s", fmt::format("  dynamic angle of repose {:.2f} +- {:.2f} deg (line fit; std {:.2f} deg; {} samples from {:.4g} "
                                  "to {:.4g} s, {} complete cycle(s) of its swing; {}; window rule {})\n    window: {}\n"
                                  "  upper {:.2f} deg, lower {:.2f} deg (their mean {:.2f} deg); regime {}\n",
                                  number(a["mean"]), number(a["stderr"]), number(a["std"]), a.value("samples", 0),
                                  number(w["from_s"]), number(w["to_s"]), a.value("cycles", 0), state, rule,
                                  w.value("note", std::string()),
                                  number(a["upper"]), number(a["lower"]), number(a["upper_lower_mean"]),
                                  j.value("regime", std::string("?"))).c_str());
    if (j.contains("early_stopped")) {
      const nlohmann::json& e = j.contains("early_stop") ? j["early_stop"] : nlohmann::json(nullptr);
      if (j.value("early_stopped", false)) {
        std::printf("  ended by the early stop: steady over enough swings, standard error at the target\n");
      } else if (e.is_object()) {
        std::printf("%s", fmt::format("  ran its full length (rotation.revolutions or duration_s): the early stop waits for a "
                                      "steady window of at least {} complete swings with a standard error of at most {:.3g} "
                                      "deg; this window has {} and {:.2f} deg{}\n",
                                      e.value("min_cycles", 0), number(e["standard_error_deg"]), a.value("cycles", 0),
                                      number(a["stderr"]), j.value("steady", false) ? "" : " and is not steady").c_str());
      } else {
        std::printf("  ran its full length (no [early_stop])\n");
      }
    }
  } else if (!j.contains("settled_bed")) {
    std::printf("  no angle measured (output.angle_interval_s = 0, or no snapshot showed a bed)\n");
  }
  if (j.contains("stages") && j["stages"].is_array()) {
    std::printf("  speed ladder (the lines above: its last stage):\n");
    for (const auto& st : j["stages"]) {
      auto number = [](const nlohmann::json& v) { return v.is_number() ? v.get<double>() : NAN; };
      const bool measured = st.contains("angle_deg") && st["angle_deg"].is_object();
      std::printf("%s", fmt::format("    {:>6.4g} rpm  {:.4g} to {:.4g} s  {}  {}\n", number(st["rpm"]), number(st["start_s"]),
                                    number(st["end_s"]),
                                    measured ? fmt::format("{:.2f} +- {:.2f} deg ({}, {})", number(st["angle_deg"]["mean"]),
                                                           number(st["angle_deg"]["stderr"]),
                                                           st.value("steady", false) ? "steady" : "NOT steady",
                                                           st.value("regime", std::string("?")))
                                             : std::string("no angle measured"),
                                    st.value("early_stopped", false) ? "ended at the early-stop target"
                                                                     : "ran its full length").c_str());
    }
  }
  if (j.contains("settled_bed")) std::printf("  settled bed: %s\n", j["settled_bed"].get<std::string>().c_str());
}

// The run's page, also for a run that failed or was interrupted; never fails the run.
void write_page(const std::filesystem::path& dir, const std::string& failure = "") {
  try {
    report::RunPageOptions o;
    o.failure = failure;
    const auto page = report::write_run_page(dir, o);
    std::printf("  report: %s\n", page.string().c_str());
  } catch (const std::exception& e) {
    log::warn("report page not written: {}", e.what());
  }
}

}  // namespace

void add_run_command(CLI::App& app) {
  auto opt = std::make_shared<RunCommandOptions>();
  CLI::App* cmd = app.add_subcommand("run", "Run a rotating-drum case: fill, settle, rotate; measure the angle of repose");
  cmd->add_option("case", opt->case_file, "case file (TOML, see docs/CASE_FILE.md); with --resume, defaults to DIR/case.toml");
  cmd->add_option("--set", opt->overrides, "override a case key, e.g. --set materials.pair.particle.particle.mu=0.75 (repeatable)");
  cmd->add_option("--out,-o", opt->out, "run folder")->capture_default_str();
  cmd->add_option("--threads,-t", opt->threads, "OpenMP threads (default: all cores)");
  cmd->add_option("--from-bed", opt->from_bed, "start from a settled bed: settled_bed.bin of a --settle-only run, or a LIGGGHTS dump custom file (its last step; LIGGGHTS type k = the case's k-th particle type)");
  cmd->add_flag("--settle-only", opt->settle_only, "fill and settle, write OUT/settled_bed.bin, stop");
  cmd->add_option("--early-stop-stderr", opt->early_stop, "stop rotating once the angle's standard error is below DEG");
  cmd->add_option("--resume", opt->resume, "continue the interrupted run in DIR from its checkpoint");
  cmd->add_option("--checkpoint-every", opt->checkpoint_every, "wall seconds between checkpoints (0 = only on Ctrl-C)")
      ->capture_default_str();
  cmd->add_flag("--quiet,-q", opt->quiet, "no progress output");
  cmd->add_flag("--dry-run", opt->dry_run,
                "print the particle-steps and the wall time they take at the engine rate measured here (a few seconds), "
                "then stop");
  cmd->add_flag("--force", opt->force, "run into a folder holding an earlier run (its outputs are deleted first), and past "
                                       "the particle, step and output limits (docs/CLI.md)");
  cmd->callback([opt] {
    drum::RunOptions ro;
    std::filesystem::path case_file = opt->case_file;
    if (!opt->resume.empty()) {
      ro.resume = true;
      ro.out_dir = opt->resume;
      if (case_file.empty()) case_file = ro.out_dir / "case.toml";
    } else {
      ro.out_dir = opt->out;
    }
    if (case_file.empty()) throw Error("run: name a case file (or --resume DIR)");
    check_options(*opt);
    const spec::CaseSpec spec = spec::load_case(case_file, opt->overrides);
    drum::Limits limits;
    limits.force = opt->force;
    const drum::DrumSetup setup = drum::make_setup(spec, limits);
    if (opt->dry_run) {
      print_estimate(setup, drum::estimate_run(setup, !opt->from_bed.empty(), opt->settle_only, opt->threads));
      return;
    }
    ro.threads = opt->threads;
    if (!opt->from_bed.empty()) ro.from_bed = opt->from_bed;
    ro.settle_only = opt->settle_only;
    ro.early_stop_stderr_deg = opt->early_stop;
    ro.checkpoint_every_s = opt->checkpoint_every;
    ro.progress = !opt->quiet;
    if (ro.resume && !std::filesystem::is_directory(ro.out_dir))
      throw Error("--resume " + ro.out_dir.string() + ": no such run folder");
    const bool created = ro.resume ? false : prepare_run_folder(ro.out_dir, opt->force);
    drum::RunResult r;
    try {
      if (!ro.resume) write_file_atomically(ro.out_dir / "case.toml", spec::to_toml(spec));
      std::signal(SIGINT, on_interrupt);
      std::signal(SIGTERM, on_interrupt);
      r = drum::run_drum(setup, ro);
      std::signal(SIGINT, SIG_DFL);
      std::signal(SIGTERM, SIG_DFL);
    } catch (const std::exception& e) {
      // a run that fails leaves the folder as it found it: gone if it made it, else without
      // the outputs it wrote; a resumed run keeps its checkpoint and outputs, and its page
      // says why it failed
      std::signal(SIGINT, SIG_DFL);
      std::signal(SIGTERM, SIG_DFL);
      std::error_code ec;
      if (created) std::filesystem::remove_all(ro.out_dir, ec);
      else if (!ro.resume) clear_run_outputs(ro.out_dir);
      else write_page(ro.out_dir, e.what());
      throw;
    }
    if (r.interrupted) {
      write_page(ro.out_dir);
      throw Error("run interrupted; resume with: grancal run --resume " + ro.out_dir.string());
    }
    print_summary(r.summary);
    if (r.particles_left == 0)
      throw RunFailed("the run lost every particle (see the LOST warnings above): the bed left the drum; " +
                      r.summary.string() + " records it");
    if (std::filesystem::exists(ro.out_dir / "snapshot.png"))
      std::printf("  snapshot: %s\n", (ro.out_dir / "snapshot.png").string().c_str());
    write_page(ro.out_dir);
  });
}

}  // namespace grancal::cli
