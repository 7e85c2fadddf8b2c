#include "grancal/campaign/synthetic.hpp"

#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "grancal/campaign/expression.hpp"
#include "grancal/core/atomic_file.hpp"
#include "grancal/core/constants.hpp"
#include "grancal/core/error.hpp"
#include "grancal/core/random.hpp"

namespace grancal::campaign {
namespace {

constexpr int kSamples = 25;  // angle samples a synthetic run "takes"

std::vector<std::string> names(const std::map<std::string, double>& vars) {
  std::vector<std::string> out;
  for (const auto& [k, v] : vars) out.push_back(k);
  return out;
}

}  // namespace

namespace {

// One speed's measurement: each sample is the formula plus N(0, noise); the mean has stderr
// noise/sqrt(n).
nlohmann::json measure(const SyntheticRun& run, double rpm, std::uint64_t seed) {
  std::map<std::string, double> vars = run.variables;
  vars["rpm"] = rpm;
  Random rng(seed);
  const double truth = Expression(run.angle_formula, names(vars)).evaluate(vars);
  double sum = 0.0, sum2 = 0.0;
  for (int i = 0; i < kSamples; ++i) {
    const double a = truth + rng.normal(0.0, run.noise_deg);
    sum += a;
    sum2 += a * a;
  }
  const double mean = sum / kSamples;
  const double var = std::max(0.0, (sum2 - kSamples * mean * mean) / (kSamples - 1));
  const double sd = std::sqrt(var);
  const bool slipping = !run.slipping_when.empty() && Expression(run.slipping_when, names(vars)).evaluate(vars) > 0.0;
  return {{"angle_deg", {{"mean", mean}, {"std", sd}, {"stderr", sd / std::sqrt(kSamples)}, {"upper", mean + sd},
                         {"lower", mean - sd}, {"samples", kSamples}}},
          {"steady_from_s", 0.5},
          {"regime", slipping ? "slipping" : "rolling"},
          {"rpm", rpm}};
}

}  // namespace

void run_synthetic(const SyntheticRun& run) {
  const auto start = std::chrono::steady_clock::now();
  if (run.rpm.size() != run.seed.size() || (run.rpm.empty() && !run.settle_only))
    throw Error("synthetic run: one --seed per --rpm expected");
  for (double rpm : run.rpm) {
    std::map<std::string, double> vars = run.variables;
    vars["rpm"] = rpm;
    if (!run.fail_when.empty() && Expression(run.fail_when, names(vars)).evaluate(vars) > 0.0)
      throw Error("synthetic run fails by design: '" + run.fail_when + "' > 0");
  }
  if (run.from_bed && !std::filesystem::exists(*run.from_bed))
    throw Error("--from-bed: no settled bed at '" + run.from_bed->string() + "'");
  std::this_thread::sleep_for(std::chrono::duration<double>(run.duration_s));
  std::filesystem::create_directories(run.out);
  if (run.settle_only) {
    write_file_atomically(run.out / "settled_bed.bin", "synthetic settled bed\n");
    return;
  }
  nlohmann::json stages = nlohmann::json::array();
  for (std::size_t k = 0; k < run.rpm.size(); ++k) {
    nlohmann::json st = measure(run, run.rpm[k], run.seed[k]);
    st["stage"] = k + 1;
    st["start_s"] = 2.0 * static_cast<double>(k);
    st["end_s"] = 2.0 * static_cast<double>(k + 1);
    stages.push_back(std::move(st));
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  nlohmann::json summary = stages.back();
  summary.erase("stage");
  summary.erase("start_s");
  summary.erase("end_s");
  summary.update({{"schema_version", output_schema_version},
                  {"experiment", "synthetic"},
                  {"particles", 1000},
                  {"lost_particles", 0},
                  {"wall_s", wall},
                  {"simulated_s", 2.0 * static_cast<double>(run.rpm.size())}});
  if (run.rpm.size() > 1) summary["stages"] = std::move(stages);
  write_file_atomically(run.out / "summary.json", summary.dump(2) + "\n");
}

}  // namespace grancal::campaign
