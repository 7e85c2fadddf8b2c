// Hidden `grancal synthetic-run`: the synthetic experiment of a test campaign, a child
// process standing in for `grancal run` (same --out/--threads/--from-bed/--settle-only
// interface, same summary.json), so that campaign tests exercise the real run paths.
#include <map>

#include "commands.hpp"
#include "grancal/campaign/synthetic.hpp"
#include "grancal/core/error.hpp"

namespace grancal::cli {
namespace {

std::map<std::string, double> parse_vars(const std::vector<std::string>& vars) {
  std::map<std::string, double> out;
  for (const std::string& v : vars) {
    const auto eq = v.find('=');
    if (eq == std::string::npos) throw ParameterError("--var", "expected name=value, got '" + v + "'");
    try {
      out[v.substr(0, eq)] = std::stod(v.substr(eq + 1));
    } catch (const std::exception&) {
      throw ParameterError("--var", "expected a number in '" + v + "'");
    }
  }
  return out;
}

}  // namespace

void add_synthetic_run_command(CLI::App& app) {
  auto run = std::make_shared<campaign::SyntheticRun>();
  auto vars = std::make_shared<std::vector<std::string>>();
  auto bed = std::make_shared<std::string>();
  auto threads = std::make_shared<int>(1);
  CLI::App* sub = app.add_subcommand("synthetic-run", "Synthetic stand-in for `run` (campaign tests)");
  sub->group("");  // hidden from --help
  sub->add_option("--angle", run->angle_formula, "Angle formula of the variables and rpm")->required();
  sub->add_option("--var", *vars, "name=value");
  sub->add_option("--fail-when", run->fail_when, "Formula; the run fails when it is > 0");
  sub->add_option("--slipping-when", run->slipping_when, "Formula; the run's regime is \"slipping\" when it is > 0");
  sub->add_option("--rpm", run->rpm, "Drum speed (repeat for a speed ladder, lowest first)");
  sub->add_option("--noise-deg", run->noise_deg, "Noise of each angle sample");
  sub->add_option("--seed", run->seed, "Noise seed (one per --rpm)");
  sub->add_option("--duration", run->duration_s, "Wall time to take (s)");
  sub->add_flag("--settle-only", run->settle_only, "Write settled_bed.bin only");
  sub->add_option("--from-bed", *bed, "Settled bed to start from (must exist)");
  sub->add_option("--out", run->out, "Run folder")->required();
  sub->add_option("--threads", *threads, "Threads (ignored)");
  // every option's storage is owned by the callback, so it outlives parsing (--threads wrote
  // into a freed int when `threads` was not captured: found by the sanitizer stage)
  sub->callback([run, vars, bed, threads] {
    (void)threads;  // accepted like `run`'s, and ignored
    run->variables = parse_vars(*vars);
    if (!bed->empty()) run->from_bed = *bed;
    campaign::run_synthetic(*run);
  });
}

}  // namespace grancal::cli
