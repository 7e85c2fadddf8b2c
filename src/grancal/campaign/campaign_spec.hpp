#pragma once
// A calibration campaign as read from its TOML file: the base case, the parameters to vary,
// the design, the test conditions (drum speeds) with the measured angle at each, and how
// the answer is weighted. See examples/sugar-calibration.toml for a commented example.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace grancal::campaign {

// One parameter to fit: a case key (e.g. "materials.pair.particle.particle.mu"), and keys
// tied to it that always take the same value (e.g. the particle-wall pair's mu).
struct Parameter {
  std::string name;               // short name for tables and formulas ("static", "rolling")
  std::string key;                // case key set with --set key=value
  std::vector<std::string> tied;  // further case keys given the same value
  std::vector<double> levels;     // full factorial levels (ascending as written)
  double lo = 0.0, hi = 0.0;      // bounds (levels' min/max when only levels are given)
};

enum class DesignKind { full_factorial, latin_hypercube, surrogate, sequential };

struct Design {
  DesignKind kind = DesignKind::full_factorial;
  int points = 0;               // latin hypercube: number of parameter sets
  std::uint64_t seed = 1;       // latin hypercube, surrogate search, sequential design
  int initial_points = 8;       // surrogate search (SearchOptions); sequential: default 6
  int budget = 30;              // parameter sets, start design included
  double min_improvement = 1e-3;
  int patience = 5;
  // sequential (calibration/sequential.hpp): sets in flight (0 = fill the workers), and the
  // stopping rule: the 95 % region's overlap with the previous one, for this many sets in a row
  int batch = 0;
  double stable_overlap = 0.9;
  int stable_sets = 3;
  // sequential: screening (docs/CALIBRATION.md, "Screening"). A set runs its screening speed
  // first and its other speeds only if the angle there lies within screen_deg of the measured
  // one; 0 = off. screen_rpm: one of the conditions' speeds (default: their median).
  double screen_deg = 0.0;
  std::optional<double> screen_rpm;
};

// The observables a run gives and a condition may measure (indices into observable_names()).
constexpr int observable_angle = 0;            // the mean dynamic angle (deg)
constexpr int observable_upper_angle = 1;      // the upper and lower angles of the surface (deg):
constexpr int observable_lower_angle = 2;      //   an S-shaped surface's two ends, summary.json angle_deg
constexpr int observable_curvature = 3;        // kappa R over the window (1), summary.json features
constexpr int observable_first_avalanche = 4;  // the angle at the first avalanche (deg), summary.json

// A further measured observable of a condition (the posterior's likelihood takes it).
struct ExtraObservable {
  int observable = observable_upper_angle;  // see observable_names()
  double value_deg = 0.0;                   // in the observable's unit (curvature: kappa R, 1)
  double uncertainty_deg = 0.0;
};

// Photos (or a video) of the real drum that give a condition's angle (photo_condition.hpp):
// the frames' mean angle, uncertainty sqrt(stderr^2 + systematic_deg^2).
struct PhotoSource {
  std::string photos;           // glob as written, resolved against the campaign's folder
  std::string video;            // or a video file, likewise
  double systematic_deg = 0.0;  // photo_systematic_deg: stated per-photo systematic error
  double stderr_deg = 0.0;      // frame-to-frame standard error of the mean (measured)
  nlohmann::json record;        // the measurement (photo::to_json): which photos gave which value
};

// A test condition: a drum speed and the angle measured there (given, or from photos).
struct Condition {
  double rpm = 0.0;
  double angle_deg = 0.0;
  std::optional<double> uncertainty_deg;  // 1-sigma of the measured angle
  double weight = 1.0;
  std::vector<ExtraObservable> extra;     // upper / lower / first-avalanche angles, curvature, with their uncertainties
  std::optional<PhotoSource> photos;
};

// Names of the observables, by index (observable_angle ... observable_first_avalanche).
const std::vector<std::string>& observable_names();
// Units of the observables, by index: "deg" for the angles, "" for the curvature (kappa R).
const std::vector<std::string>& observable_units();

enum class ExperimentKind { drum, synthetic };

// The synthetic experiment: a stand-in for `grancal run` with a known answer, run as a
// child process like a drum run so that scheduling, store, resume and MPI are the same.
struct Synthetic {
  std::string angle_formula;        // of the parameter names and "rpm"
  double noise_deg = 0.0;           // Gaussian noise on each run's mean angle
  double duration_lo_s = 0.05;      // each run sleeps a duration in [lo, hi] (by run id)
  double duration_hi_s = 0.05;
  double settle_s = 0.0;            // duration of a --settle-only fill
  std::string fail_when;            // optional formula: the run fails when it is > 0
  std::string slipping_when;        // optional formula: the run's regime is "slipping" when it is > 0
};

struct Experiment {
  ExperimentKind kind = ExperimentKind::drum;
  int threads_per_run = 0;                  // 0 = chosen to fill the cores
  std::optional<double> early_stop_stderr;  // degrees; passed as --early-stop-stderr
  bool reuse_beds = true;                   // one settled fill per parameter set
  std::string speed_key = "rotation.speed_rpm";  // the case key of the drum speed
  // One run per parameter set through all its speeds, lowest first (the case's speed ladder,
  // rotation.step_up_rpm): each speed held until its angle is steady and measured, then
  // stepped up; one fill and one start-up per set instead of one per speed.
  bool speed_ladder = false;
  Synthetic synthetic;
};

// The case key of a speed ladder's later speeds (spec::RotationSpec::step_up_rpm).
inline constexpr const char* ladder_key = "rotation.step_up_rpm";

struct AnswerSettings {
  double coverage_sigma = 1.0;
  int region_grid = 41;
  bool acceptable_region = true;
};

struct CampaignSpec {
  std::filesystem::path file;               // the campaign file itself
  std::string name;
  std::optional<std::filesystem::path> base_case;  // resolved against the campaign's folder
  std::uint64_t seed = 1;                   // noise seed of the synthetic experiment
  Experiment experiment;
  std::vector<Parameter> parameters;
  Design design;
  std::vector<Condition> conditions;
  AnswerSettings answer;

  std::vector<std::string> parameter_names() const;
  std::vector<std::pair<double, double>> bounds() const;
};

// Reads and checks a campaign file. Throws grancal::InputError (file:line) for a syntax
// error, an unknown or missing key, a wrong type, or a level outside physical bounds.
CampaignSpec load_campaign(const std::filesystem::path& file);

// A hex digest of everything that decides which runs a campaign makes and what they give
// (experiment, base case content, parameters, design, speeds; the measurements too for a
// surrogate design, which they steer). Stored in the results database for --resume.
std::string definition_hash(const CampaignSpec& spec);

std::string to_string(DesignKind kind);

}  // namespace grancal::campaign
