// `grancal calibrate CAMPAIGN --out DIR [--resume]`: runs a friction calibration campaign
// (design of experiments over drum runs) and writes its answer. Under `mpirun -np N` rank 0
// coordinates and the other ranks run the jobs.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fmt/format.h>

#include "commands.hpp"
#include "grancal/campaign/calibrate.hpp"
#include "grancal/campaign/campaign_spec.hpp"
#include "grancal/campaign/point_source.hpp"
#include "grancal/campaign/posterior_answer.hpp"
#include "grancal/campaign/report.hpp"
#include "grancal/campaign/store.hpp"
#include "grancal/core/log.hpp"
#include "grancal/drum/dry_run.hpp"
#include "grancal/spec/case.hpp"
#include "grancal/report/campaign_page.hpp"

namespace grancal::cli {
namespace {

// The answer of the runs finished so far, for the progress page: recomputed when runs have
// finished since. It runs on the coordinator between its runs' records, so it waits at least
// ten times its own last duration (0.2-0.5 s for a few dozen runs): a campaign of runs that
// take minutes gets it after every run, one of stand-in runs that take milliseconds loses at
// most a tenth of its time to it. None while it cannot be computed (no successful run yet).
struct AnswerSoFar {
  std::optional<nlohmann::json> analysis;
  int runs = -1;  // the successful runs it was computed from
  std::chrono::steady_clock::time_point at;
  std::chrono::steady_clock::duration took{};
};

void update_answer_so_far(AnswerSoFar& a, const campaign::CampaignSpec& spec, const std::filesystem::path& out, int done) {
  const auto start = std::chrono::steady_clock::now();
  if (done == a.runs || start - a.at < 10 * a.took) return;
  try {
    a.analysis = campaign::analyse_campaign(spec, campaign::Store::open_read_only(out / "campaign.sqlite").runs());
    a.runs = done;
  } catch (const std::exception&) {
    a.analysis.reset();
    a.runs = -1;
  }
  a.at = std::chrono::steady_clock::now();
  a.took = a.at - start;
}

// Rewrites OUT/report.html as runs finish (at most once a second, and always at the end), so
// that the page doubles as a progress page, with the answer of the runs so far. A page that
// cannot be written is a warning only.
auto progress_page() {
  auto last = std::make_shared<std::chrono::steady_clock::time_point>();
  auto so_far = std::make_shared<AnswerSoFar>();
  return [last, so_far](const campaign::CampaignSpec& spec, const std::filesystem::path& out, const campaign::Progress& p,
                        bool complete) {
    const auto now = std::chrono::steady_clock::now();
    if (!complete && now - *last < std::chrono::seconds(1)) return;
    *last = now;
    report::CampaignContext ctx;
    for (const campaign::Condition& c : spec.conditions) ctx.measured.push_back({c.rpm, c.angle_deg, c.uncertainty_deg.value_or(0.0)});
    ctx.total = p.total;
    ctx.search = p.search;
    ctx.running = p.running;
    ctx.complete = complete;
    if (!complete && p.done > 0) {
      update_answer_so_far(*so_far, spec, out, p.done);
      if (so_far->runs >= 0) {
        ctx.answer_so_far = so_far->analysis;
        ctx.answer_so_far_runs = so_far->runs;
      }
    }
    try {
      const auto page = report::write_campaign_page(out, ctx);
      if (complete) log::info("report: {}", page.string());
    } catch (const std::exception& e) {
      log::warn("report page not written: {}", e.what());
    }
  };
}

}  // namespace

namespace {

// The campaign's work without running it: parameter sets x (one settled fill per set when
// beds are reused, else one per run) + one rotation per speed, each from the base case with
// the first set's parameters; the engine rate measured on the base case's fill.
void dry_run(const campaign::CalibrateOptions& o) {
  const campaign::CampaignSpec spec = campaign::load_campaign(o.campaign);
  const int sets = campaign::make_point_source(spec)->planned();
  std::printf("%s", fmt::format("dry run of campaign '{}' (nothing simulated, nothing written): {} parameter sets x {} speeds = "
                                "{} runs at most\n",
                                spec.name, sets, spec.conditions.size(), sets * static_cast<int>(spec.conditions.size())).c_str());
  if (spec.experiment.kind == campaign::ExperimentKind::synthetic || !spec.base_case) {
    std::printf("  synthetic experiment: no DEM work\n");
    return;
  }
  std::vector<std::string> first;
  const std::vector<campaign::ParameterSet> design =
      spec.design.kind == campaign::DesignKind::surrogate || spec.design.kind == campaign::DesignKind::sequential
          ? std::vector<campaign::ParameterSet>{}
          : campaign::fixed_design(spec);
  for (std::size_t i = 0; i < spec.parameters.size(); ++i) {
    const double v = design.empty() ? 0.5 * (spec.parameters[i].lo + spec.parameters[i].hi) : design.front().values[i];
    first.push_back(spec.parameters[i].key + "=" + fmt::format("{}", v));
    for (const std::string& k : spec.parameters[i].tied) first.push_back(k + "=" + fmt::format("{}", v));
  }
  double settle = 0, rotate = 0, rate = 0;
  for (const campaign::Condition& c : spec.conditions) {
    std::vector<std::string> overrides = first;
    overrides.push_back(spec.experiment.speed_key + "=" + fmt::format("{}", c.rpm));
    const drum::DrumSetup setup = drum::make_setup(spec::load_case(*spec.base_case, overrides));
    const bool measure = rate == 0;
    const drum::RunEstimate e = drum::estimate_run(setup, false, false, o.threads_per_run, measure ? 2.0 : 0.0);
    if (measure) rate = e.rate;
    settle = e.settle_steps * static_cast<double>(e.placed);
    rotate += e.rotate_steps * static_cast<double>(e.rotating);
  }
  const double per_set = (spec.experiment.reuse_beds ? settle : settle * static_cast<double>(spec.conditions.size())) + rotate;
  const double total = per_set * sets;
  const double wall = rate > 0 ? total / rate : 0;
  std::printf("%s", fmt::format("  per parameter set: at most {:.4g} particle-steps (settling {} ; rotation at every speed "
                                "{:.4g})\n  campaign: at most {:.4g} particle-steps\n"
                                "  engine rate measured on the base case's fill after a fall of 0.06 s: {:.3g} "
                                "particle-steps/s per run\n"
                                "  estimated: {:.0f} s ({:.1f} h) of one run's cores with every run to its full length (an "
                                "early stop ends runs earlier); divide by the runs at once (--jobs) for the wall time\n",
                                per_set, spec.experiment.reuse_beds ? fmt::format("{:.4g} once", settle)
                                                                    : fmt::format("{:.4g} per run", settle),
                                rotate, total, rate, wall, wall / 3600).c_str());
}

}  // namespace

void add_calibrate_command(CLI::App& app) {
  auto opts = std::make_shared<campaign::CalibrateOptions>();
  auto quiet = std::make_shared<bool>(false);
  auto credibility = std::make_shared<std::string>();
  auto json = std::make_shared<bool>(false);
  CLI::App* sub = app.add_subcommand("calibrate", "Run a calibration campaign (design of drum runs) and fit the friction");
  sub->add_option("campaign", opts->campaign, "Campaign file (TOML), e.g. examples/quick-calibration.toml")
      ->check(CLI::ExistingFile);
  sub->add_option("--out,-o", opts->out, "Output folder (default: <campaign stem>-calibration)");
  sub->add_flag("--resume", opts->resume, "Continue the campaign in --out: finished runs are kept and not run again");
  sub->add_flag("--retry-failed", opts->retry_failed, "With --resume: run the failed runs again");
  sub->add_option("--jobs,-j", opts->jobs, "Runs at once on this machine (default: fill the cores)")->check(CLI::NonNegativeNumber);
  sub->add_option("--threads-per-run", opts->threads_per_run, "Threads of each run (default: the campaign's, else fill the cores)")
      ->check(CLI::NonNegativeNumber);
  sub->add_option("--checkpoint-every", opts->checkpoint_every_s,
                  "Wall seconds between each drum run's checkpoints (0: none); a campaign killed and resumed continues "
                  "its runs in flight from their last checkpoint")
      ->capture_default_str();
  sub->add_flag("--no-answer", [opts](std::int64_t) { opts->analyse = false; }, "Only run; do not analyse the results");
  sub->add_flag("--quiet,-q", *quiet, "Print warnings and the answer only");
  auto dry = std::make_shared<bool>(false);
  sub->add_flag("--dry-run", *dry,
                "print the runs, their particle-steps and the time they take at the engine rate measured here, then stop");
  sub->add_flag("--check", opts->check_only, "Read and check the campaign and its base case, then stop (runs nothing)");
  sub->add_option("--credibility", *credibility,
                  "name=value,... (the campaign's parameter names): print the smallest credible level whose region holds "
                  "this point, from --out DIR's calibration.json (0 at the most probable point, near 1 far outside); runs nothing");
  sub->add_flag("--answer-so-far", opts->answer_so_far,
                "Print the answer of the runs --out DIR's store holds now (also while the campaign runs elsewhere); "
                "runs nothing, writes nothing; with --credibility: the credibility of a point in that answer");
  sub->add_flag("--json", *json,
                "With --credibility: print {\"credibility\": x}; with --answer-so-far: print the calibration.json document");
  sub->callback([opts, quiet, dry, credibility, json] {
    if (*quiet) log::set_level(log::Level::warn);
    if (!credibility->empty()) {
      if (opts->out.empty()) throw CLI::ValidationError("--credibility", "needs --out DIR (the campaign's output folder)");
      if (opts->answer_so_far && opts->campaign.empty())
        throw CLI::ValidationError("--answer-so-far", "needs the campaign file (grancal calibrate CAMPAIGN --out DIR ...)");
      // with --answer-so-far: of the posterior of the runs in DIR's store now, else of DIR/calibration.json
      double c = 0;
      if (opts->answer_so_far) {
        const nlohmann::json doc = campaign::answer_so_far_document(campaign::load_campaign(opts->campaign), opts->out);
        c = campaign::credibility_in(doc, fmt::format("the answer so far of '{}'", (opts->out / "campaign.sqlite").string()),
                                     *credibility);
      } else {
        c = campaign::credibility_of(opts->out, *credibility);
      }
      if (*json) std::printf("{\"credibility\": %.6g}\n", c);
      else std::printf("credibility %.4g: the point lies on the boundary of the %.1f %% credible region\n", c, 100.0 * c);
      return;
    }
    if (*json && !opts->answer_so_far) throw CLI::ValidationError("--json", "only with --credibility or --answer-so-far");
    opts->json = *json;
    if (!std::isfinite(opts->checkpoint_every_s) || opts->checkpoint_every_s < 0.0)
      throw CLI::ValidationError("--checkpoint-every", fmt::format("{}: expected wall seconds >= 0 (0: no checkpoints)",
                                                                   opts->checkpoint_every_s));
    if (opts->campaign.empty()) throw CLI::ValidationError("campaign", "a campaign file is required (or --credibility with --out)");
    if (opts->answer_so_far && (opts->resume || *dry || opts->check_only))
      throw CLI::ValidationError("--answer-so-far", "runs nothing: not with --resume, --dry-run or --check");
    if (*dry) {
      dry_run(*opts);
      return;
    }
    opts->on_progress = progress_page();
    const int rc = campaign::calibrate(*opts);
    if (rc != 0) std::exit(rc);
  });
}

}  // namespace grancal::cli
