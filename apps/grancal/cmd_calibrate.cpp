// `grancal calibrate CAMPAIGN --out DIR [--resume]`: runs a friction calibration campaign
// (design of experiments over drum runs) and writes its answer. Under `mpirun -np N` rank 0
// coordinates and the other ranks run the jobs.
#include <cstdlib>

#include "commands.hpp"
#include "grancal/campaign/calibrate.hpp"
#include "grancal/core/log.hpp"

namespace grancal::cli {

void add_calibrate_command(CLI::App& app) {
  auto opts = std::make_shared<campaign::CalibrateOptions>();
  auto quiet = std::make_shared<bool>(false);
  CLI::App* sub = app.add_subcommand("calibrate", "Run a calibration campaign (design of drum runs) and fit the friction");
  sub->add_option("campaign", opts->campaign, "Campaign file (TOML), e.g. examples/quick-calibration.toml")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--out,-o", opts->out, "Output folder (default: <campaign stem>-calibration)");
  sub->add_flag("--resume", opts->resume, "Continue the campaign in --out: finished runs are kept and not run again");
  sub->add_flag("--retry-failed", opts->retry_failed, "With --resume: run the failed runs again");
  sub->add_option("--jobs,-j", opts->jobs, "Runs at once on this machine (default: fill the cores)")->check(CLI::NonNegativeNumber);
  sub->add_option("--threads-per-run", opts->threads_per_run, "Threads of each run (default: the campaign's, else fill the cores)")
      ->check(CLI::NonNegativeNumber);
  sub->add_flag("--no-answer", [opts](std::int64_t) { opts->analyse = false; }, "Only run; do not analyse the results");
  sub->add_flag("--quiet,-q", *quiet, "Print warnings and the answer only");
  sub->callback([opts, quiet] {
    if (*quiet) log::set_level(log::Level::warn);
    const int rc = campaign::calibrate(*opts);
    if (rc != 0) std::exit(rc);
  });
}

}  // namespace grancal::cli
