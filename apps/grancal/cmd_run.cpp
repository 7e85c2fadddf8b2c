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
};

void print_estimate(const drum::DrumSetup& setup, const drum::RunEstimate& e) {
  std::printf("%s", fmt::format("dry run of {} (nothing simulated, nothing written):\n"
                                "  particles: {} placed, {} rotating; dt {:.3g} s\n"
                                "  settle: at most {:.4g} steps ({:.3g} s cap); rotation: {:.4g} steps ({:.4g} s)\n"
                                "  work: at most {:.4g} particle-steps\n"
                                "  engine rate measured on this case's placed fill ({} threads): {:.3g} particle-steps/s\n"
                                "  estimated wall time: at most {:.0f} s ({:.1f} min); settling usually ends earlier, "
                                "a settled bed has more contacts than the loose fill\n",
                                setup.spec.info.name, e.placed, e.rotating, setup.timestep.dt, e.settle_steps,
                                setup.spec.settling.max_time_s, e.rotate_steps, setup.rotation_time, e.particle_steps,
                                e.threads, e.rate, e.wall_s, e.wall_s / 60.0).c_str());
}

extern "C" void on_interrupt(int) { drum::request_stop(); }

void print_summary(const std::filesystem::path& path) {
  std::ifstream in(path);
  const nlohmann::json j = nlohmann::json::parse(in);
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
                                  "to {:.4g} s; {}; window rule {})\n    window: {}\n"
                                  "  upper {:.2f} deg, lower {:.2f} deg (their mean {:.2f} deg); regime {}\n",
                                  number(a["mean"]), number(a["stderr"]), number(a["std"]), a.value("samples", 0),
                                  number(w["from_s"]), number(w["to_s"]), state, rule, w.value("note", std::string()),
                                  number(a["upper"]), number(a["lower"]), number(a["upper_lower_mean"]),
                                  j.value("regime", std::string("?"))).c_str());
  } else if (!j.contains("settled_bed")) {
    std::printf("  no angle measured (output.angle_interval_s = 0, or no snapshot showed a bed)\n");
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
    const spec::CaseSpec spec = spec::load_case(case_file, ro.resume && opt->case_file.empty() ? std::vector<std::string>{} : opt->overrides);
    const drum::DrumSetup setup = drum::make_setup(spec);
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
    std::filesystem::create_directories(ro.out_dir);
    if (!ro.resume) write_file_atomically(ro.out_dir / "case.toml", spec::to_toml(spec));
    std::signal(SIGINT, on_interrupt);
    std::signal(SIGTERM, on_interrupt);
    drum::RunResult r;
    try {
      r = drum::run_drum(setup, ro);
    } catch (const std::exception& e) {
      write_page(ro.out_dir, e.what());
      throw;
    }
    std::signal(SIGINT, SIG_DFL);
    std::signal(SIGTERM, SIG_DFL);
    if (r.interrupted) {
      write_page(ro.out_dir);
      throw Error("run interrupted; resume with: grancal run --resume " + ro.out_dir.string());
    }
    print_summary(r.summary);
    if (std::filesystem::exists(ro.out_dir / "snapshot.png"))
      std::printf("  snapshot: %s\n", (ro.out_dir / "snapshot.png").string().c_str());
    write_page(ro.out_dir);
  });
}

}  // namespace grancal::cli
