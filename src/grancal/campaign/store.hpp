#pragma once
// The results store: DIR/campaign.sqlite. Table `runs` holds one row per finished run
// (parameters, condition, status, angle statistics, regime, wall time, grancal version);
// table `sets` every parameter set handed out (number, parameters), so that a resume knows the
// sets that were in flight; table `meta` the campaign's name, definition hash and parameter names. Each run is
// written in its own transaction by the coordinator only, so a campaign killed at any
// moment keeps every run that finished (WAL journal, synchronous=FULL).
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

struct sqlite3;

namespace grancal::campaign {

struct AngleStats {
  double mean = 0.0, std = 0.0, stderr_ = 0.0, upper = 0.0, lower = 0.0;
  int samples = 0;
};

struct RunRecord {
  int run = 0;                  // campaign-wide run number, from 1
  int point = 0;                // parameter set number (the thesis's Table 4 "Run")
  double rpm = 0.0;             // the condition
  std::vector<double> params;   // in the campaign's parameter order
  std::string status;           // "ok" or "failed"
  AngleStats angle;
  std::string regime;
  double steady_from_s = 0.0;   // NaN (NULL in the table): the run never became steady
  double curvature = NAN;       // kappa R of the surface over the angle's window (summary.json features)
  double first_avalanche_deg = NAN;  // the angle at the first avalanche (NaN: none seen, or not stored)
  double wall_s = 0.0;
  double simulated_s = 0.0;
  long particles = 0;
  long lost_particles = 0;
  bool bed_reused = false;
  std::string message;          // why a run failed
  std::string grancal_version;
};

struct StoredSet {
  int point = 0;
  std::vector<double> params;
};

class Store {
 public:
  // Creates a new database (atomically: a temporary file renamed into place). Throws
  // grancal::Error if the file exists already (continue it with --resume).
  static Store create(const std::filesystem::path& file, const std::string& campaign_name,
                      const std::string& definition_hash, const std::vector<std::string>& parameter_names);
  // Opens an existing database to continue it. Throws grancal::Error, leaving the file
  // untouched, if it is not a campaign database or belongs to another campaign definition.
  static Store open_for_resume(const std::filesystem::path& file, const std::string& definition_hash);
  // Opens an existing database to read it (reports), also while a campaign writes to it.
  // Throws grancal::Error if it is missing or not a campaign database.
  static Store open_read_only(const std::filesystem::path& file);

  Store(Store&& other) noexcept;
  Store& operator=(Store&& other) noexcept;
  Store(const Store&) = delete;
  Store& operator=(const Store&) = delete;
  ~Store();

  // Inserts (or replaces, for a retried run) one run, in one transaction.
  void record(const RunRecord& run);
  std::vector<RunRecord> runs() const;
  // A parameter set handed out (kept if it is there already), in its own statement.
  void record_set(int point, const std::vector<double>& params);
  std::vector<StoredSet> sets() const;  // by number; none in a database written before the table
  std::vector<std::string> parameter_names() const;
  std::string campaign_name() const;
  std::string definition_hash() const;  // of the campaign definition that created it
  const std::filesystem::path& file() const { return file_; }

 private:
  Store(sqlite3* db, std::filesystem::path file) : db_(db), file_(std::move(file)) {}
  sqlite3* db_ = nullptr;
  std::filesystem::path file_;
};

}  // namespace grancal::campaign
