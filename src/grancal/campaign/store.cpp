#include "grancal/campaign/store.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <sqlite3.h>
#include <unistd.h>
#include <utility>

#include <nlohmann/json.hpp>

#include "grancal/core/error.hpp"

namespace grancal::campaign {
namespace {

constexpr const char* kSchema = R"sql(
CREATE TABLE meta (key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE runs (
  run INTEGER PRIMARY KEY,
  point INTEGER NOT NULL,
  condition_rpm REAL NOT NULL,
  parameters TEXT NOT NULL,          -- JSON object: parameter name -> value
  status TEXT NOT NULL CHECK (status IN ('ok', 'failed')),
  angle_mean REAL, angle_std REAL, angle_stderr REAL, angle_upper REAL, angle_lower REAL,
  angle_samples INTEGER,
  regime TEXT,
  steady_from_s REAL,
  wall_s REAL,
  simulated_s REAL,
  particles INTEGER,
  lost_particles INTEGER,
  bed_reused INTEGER NOT NULL DEFAULT 0,
  message TEXT,
  grancal_version TEXT NOT NULL,
  finished_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%SZ', 'now')),
  curvature REAL,
  first_avalanche_deg REAL
);
)sql";

// Every parameter set handed out, when it was handed out (before any of its runs finished), so
// that a resumed sequential design gets back the sets that were in flight under their numbers.
// Added after the first schema: created on resume where missing; a read of an older database
// finds no sets.
constexpr const char* kSetsTable = R"sql(
CREATE TABLE IF NOT EXISTS sets (
  point INTEGER PRIMARY KEY,
  parameters TEXT NOT NULL,          -- JSON object: parameter name -> value
  handed_out_at TEXT NOT NULL DEFAULT (strftime('%Y-%m-%dT%H:%M:%SZ', 'now'))
);
)sql";

// Columns added after the first schema, with their types: a database written before them is
// given them (NULL for its runs) when it is resumed, and read with NULLs when it is only read.
constexpr std::pair<const char*, const char*> kLaterColumns[] = {{"curvature", "REAL"}, {"first_avalanche_deg", "REAL"}};

void check(sqlite3* db, int rc, const std::string& what) {
  if (rc != SQLITE_OK && rc != SQLITE_DONE && rc != SQLITE_ROW)
    throw Error("results database: " + what + ": " + (db ? sqlite3_errmsg(db) : sqlite3_errstr(rc)));
}

void exec(sqlite3* db, const std::string& sql) {
  char* err = nullptr;
  const int rc = sqlite3_exec(db, sql.c_str(), nullptr, nullptr, &err);
  if (rc != SQLITE_OK) {
    std::string msg = err ? err : sqlite3_errstr(rc);
    sqlite3_free(err);
    throw Error("results database: " + msg);
  }
}

sqlite3* open_db(const std::filesystem::path& file, int flags) {
  sqlite3* db = nullptr;
  const int rc = sqlite3_open_v2(file.c_str(), &db, flags, nullptr);
  if (rc != SQLITE_OK) {
    std::string msg = db ? sqlite3_errmsg(db) : sqlite3_errstr(rc);
    sqlite3_close(db);
    throw Error("cannot open results database '" + file.string() + "': " + msg);
  }
  sqlite3_busy_timeout(db, 5000);
  return db;
}

// A prepared statement, finalised on scope exit.
class Statement {
 public:
  Statement(sqlite3* db, const char* sql) : db_(db) { check(db, sqlite3_prepare_v2(db, sql, -1, &stmt_, nullptr), "prepare"); }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  void bind(int i, double v) { check(db_, sqlite3_bind_double(stmt_, i, v), "bind"); }
  void bind(int i, long v) { check(db_, sqlite3_bind_int64(stmt_, i, v), "bind"); }
  void bind(int i, int v) { check(db_, sqlite3_bind_int(stmt_, i, v), "bind"); }
  void bind(int i, const std::string& v) {
    check(db_, sqlite3_bind_text(stmt_, i, v.c_str(), static_cast<int>(v.size()), SQLITE_TRANSIENT), "bind");
  }
  bool step() {
    const int rc = sqlite3_step(stmt_);
    check(db_, rc, "step");
    return rc == SQLITE_ROW;
  }
  // NULL (SQLite stores a bound NaN as NULL) reads back as NaN
  double real(int c) const {
    return sqlite3_column_type(stmt_, c) == SQLITE_NULL ? NAN : sqlite3_column_double(stmt_, c);
  }
  int integer(int c) const { return sqlite3_column_int(stmt_, c); }
  long int64(int c) const { return static_cast<long>(sqlite3_column_int64(stmt_, c)); }
  std::string text(int c) const {
    const unsigned char* t = sqlite3_column_text(stmt_, c);
    return t ? reinterpret_cast<const char*>(t) : "";
  }

 private:
  sqlite3* db_;
  sqlite3_stmt* stmt_ = nullptr;
};

std::string meta_value(sqlite3* db, const std::string& key) {
  Statement s(db, "SELECT value FROM meta WHERE key = ?1");
  s.bind(1, key);
  return s.step() ? s.text(0) : "";
}

void set_durable_journal(sqlite3* db) {
  exec(db, "PRAGMA journal_mode=WAL; PRAGMA synchronous=FULL;");
}

bool has_column(sqlite3* db, const char* column);  // of the runs table (defined below)
bool has_table(sqlite3* db, const char* table);

// The parameter names of the meta table, checked (defined below with the other checked rows).
std::vector<std::string> read_parameter_names(sqlite3* db, const std::filesystem::path& file);

}  // namespace

Store Store::create(const std::filesystem::path& file, const std::string& campaign_name, const std::string& definition_hash,
                    const std::vector<std::string>& parameter_names) {
  if (std::filesystem::exists(file))
    throw Error("results database '" + file.string() + "' exists already: continue it with --resume, or choose another --out");
  const std::filesystem::path tmp = file.string() + ".tmp." + std::to_string(::getpid());
  std::filesystem::remove(tmp);
  {
    sqlite3* db = open_db(tmp, SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE);
    Store building(db, tmp);
    exec(db, "BEGIN");
    exec(db, kSchema);
    exec(db, kSetsTable);
    const std::pair<std::string, std::string> rows[] = {{"campaign_name", campaign_name},
                                                        {"definition_hash", definition_hash},
                                                        {"parameter_names", nlohmann::json(parameter_names).dump()},
                                                        {"created_by", std::string("grancal ") + GRANCAL_VERSION}};
    for (const auto& [k, v] : rows) {
      Statement s(db, "INSERT INTO meta (key, value) VALUES (?1, ?2)");
      s.bind(1, k);
      s.bind(2, v);
      s.step();
    }
    exec(db, "COMMIT");
  }
  std::filesystem::rename(tmp, file);
  Store store(open_db(file, SQLITE_OPEN_READWRITE), file);
  set_durable_journal(store.db_);
  return store;
}

Store Store::open_for_resume(const std::filesystem::path& file, const std::string& definition_hash) {
  if (!std::filesystem::exists(file)) throw Error("--resume: no results database at '" + file.string() + "'");
  {
    Store probe(open_db(file, SQLITE_OPEN_READONLY), file);
    std::string stored;
    try {
      stored = meta_value(probe.db_, "definition_hash");
    } catch (const Error&) {
      throw Error("--resume: '" + file.string() + "' is not a grancal campaign database");
    }
    if (stored != definition_hash)
      throw Error("--resume: '" + file.string() + "' belongs to another campaign definition (stored hash " + stored +
                  ", this campaign " + definition_hash + "); the database was left untouched");
  }
  Store store(open_db(file, SQLITE_OPEN_READWRITE), file);
  set_durable_journal(store.db_);
  for (const auto& [column, type] : kLaterColumns)
    if (!has_column(store.db_, column)) exec(store.db_, fmt::format("ALTER TABLE runs ADD COLUMN {} {}", column, type));
  if (!has_table(store.db_, "sets")) exec(store.db_, kSetsTable);
  return store;
}

Store Store::open_read_only(const std::filesystem::path& file) {
  if (!std::filesystem::exists(file)) throw Error("no results database at '" + file.string() + "'");
  Store store(open_db(file, SQLITE_OPEN_READONLY), file);
  try {
    (void)store.parameter_names();
  } catch (const std::exception&) {
    throw Error("'" + file.string() + "' is not a grancal campaign database");
  }
  return store;
}

std::vector<std::string> Store::parameter_names() const {
  return read_parameter_names(db_, file_);
}

std::string Store::campaign_name() const { return meta_value(db_, "campaign_name"); }
std::string Store::definition_hash() const { return meta_value(db_, "definition_hash"); }

Store::Store(Store&& other) noexcept : db_(other.db_), file_(std::move(other.file_)) { other.db_ = nullptr; }
Store& Store::operator=(Store&& other) noexcept {
  if (this != &other) {
    sqlite3_close(db_);
    db_ = other.db_;
    file_ = std::move(other.file_);
    other.db_ = nullptr;
  }
  return *this;
}
Store::~Store() { sqlite3_close(db_); }

namespace {

bool has_table(sqlite3* db, const char* table) {
  Statement s(db, "SELECT 1 FROM sqlite_master WHERE type = 'table' AND name = ?1");
  s.bind(1, std::string(table));
  return s.step();
}

bool has_column(sqlite3* db, const char* column) {
  Statement s(db, "SELECT 1 FROM pragma_table_info('runs') WHERE name = ?1");
  s.bind(1, std::string(column));
  return s.step();
}

// The JSON columns of a database someone may have edited or damaged: refused with the row
// and what was expected, never with the JSON library's text.
std::vector<std::string> read_parameter_names(sqlite3* db, const std::filesystem::path& file) {
  const std::string text = meta_value(db, "parameter_names");
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  if (j.is_array() && std::all_of(j.begin(), j.end(), [](const nlohmann::json& e) { return e.is_string(); }))
    return j.get<std::vector<std::string>>();
  throw Error("results database '" + file.string() + "': damaged meta row 'parameter_names' (expected a JSON array of "
              "names, found '" + text.substr(0, 80) + "')");
}

// `row`: which row, for the message ("run 12", "set 3")
std::vector<double> parameter_values(const std::string& text, const std::vector<std::string>& names,
                                     const std::filesystem::path& file, const std::string& row) {
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, false);
  std::vector<double> out;
  if (j.is_object()) {
    for (const std::string& n : names) {
      const auto it = j.find(n);
      if (it == j.end()) { out.push_back(0.0); continue; }
      if (!it->is_number()) break;
      out.push_back(it->get<double>());
    }
    if (out.size() == names.size()) return out;
  }
  throw Error(fmt::format("results database '{}': {}: damaged 'parameters' column (expected a JSON object of numbers "
                          "named {}, found '{}')",
                          file.string(), row, nlohmann::json(names).dump(), text.substr(0, 80)));
}

// The 'parameters' column: a JSON object of the values by the meta row's names (the reverse
// of parameter_values).
std::string parameters_text(sqlite3* db, const std::filesystem::path& file, const std::vector<double>& values) {
  const std::vector<std::string> names = read_parameter_names(db, file);
  nlohmann::json j = nlohmann::json::object();
  for (std::size_t i = 0; i < values.size() && i < names.size(); ++i) j[names[i]] = values[i];
  return j.dump();
}

}  // namespace

void Store::record(const RunRecord& r) {
  const std::string params = parameters_text(db_, file_, r.params);
  exec(db_, "BEGIN IMMEDIATE");
  try {
    Statement s(db_, R"sql(INSERT OR REPLACE INTO runs (run, point, condition_rpm, parameters, status,
        angle_mean, angle_std, angle_stderr, angle_upper, angle_lower, angle_samples, regime, steady_from_s,
        wall_s, simulated_s, particles, lost_particles, bed_reused, message, grancal_version, curvature, first_avalanche_deg)
        VALUES (?1, ?2, ?3, ?4, ?5, ?6, ?7, ?8, ?9, ?10, ?11, ?12, ?13, ?14, ?15, ?16, ?17, ?18, ?19, ?20, ?21, ?22))sql");
    s.bind(1, r.run);
    s.bind(2, r.point);
    s.bind(3, r.rpm);
    s.bind(4, params);
    s.bind(5, r.status);
    s.bind(6, r.angle.mean);
    s.bind(7, r.angle.std);
    s.bind(8, r.angle.stderr_);
    s.bind(9, r.angle.upper);
    s.bind(10, r.angle.lower);
    s.bind(11, r.angle.samples);
    s.bind(12, r.regime);
    s.bind(13, r.steady_from_s);
    s.bind(14, r.wall_s);
    s.bind(15, r.simulated_s);
    s.bind(16, r.particles);
    s.bind(17, r.lost_particles);
    s.bind(18, r.bed_reused ? 1 : 0);
    s.bind(19, r.message);
    s.bind(20, r.grancal_version);
    s.bind(21, r.curvature);
    s.bind(22, r.first_avalanche_deg);
    s.step();
  } catch (...) {
    exec(db_, "ROLLBACK");
    throw;
  }
  exec(db_, "COMMIT");
}

std::vector<RunRecord> Store::runs() const {
  const std::vector<std::string> names = read_parameter_names(db_, file_);
  std::string later;  // NULL for the columns of a database written before them
  for (const auto& [column, type] : kLaterColumns) later += has_column(db_, column) ? fmt::format(", {}", column) : ", NULL";
  const std::string sql = R"sql(SELECT run, point, condition_rpm, parameters, status, angle_mean, angle_std, angle_stderr,
      angle_upper, angle_lower, angle_samples, regime, steady_from_s, wall_s, simulated_s, particles, lost_particles,
      bed_reused, message, grancal_version)sql" + later + " FROM runs ORDER BY run";
  Statement s(db_, sql.c_str());
  std::vector<RunRecord> out;
  while (s.step()) {
    RunRecord r;
    r.run = s.integer(0);
    r.point = s.integer(1);
    r.rpm = s.real(2);
    r.params = parameter_values(s.text(3), names, file_, fmt::format("run {}", r.run));
    r.status = s.text(4);
    r.angle = {s.real(5), s.real(6), s.real(7), s.real(8), s.real(9), s.integer(10)};
    r.regime = s.text(11);
    r.steady_from_s = s.real(12);
    r.wall_s = s.real(13);
    r.simulated_s = s.real(14);
    r.particles = s.int64(15);
    r.lost_particles = s.int64(16);
    r.bed_reused = s.integer(17) != 0;
    r.message = s.text(18);
    r.grancal_version = s.text(19);
    r.curvature = s.real(20);
    r.first_avalanche_deg = s.real(21);
    out.push_back(std::move(r));
  }
  return out;
}

void Store::record_set(int point, const std::vector<double>& params) {
  Statement s(db_, "INSERT OR IGNORE INTO sets (point, parameters) VALUES (?1, ?2)");
  s.bind(1, point);
  s.bind(2, parameters_text(db_, file_, params));
  s.step();
}

std::vector<StoredSet> Store::sets() const {
  std::vector<StoredSet> out;
  if (!has_table(db_, "sets")) return out;
  const std::vector<std::string> names = read_parameter_names(db_, file_);
  Statement s(db_, "SELECT point, parameters FROM sets ORDER BY point");
  while (s.step()) {
    StoredSet set;
    set.point = s.integer(0);
    set.params = parameter_values(s.text(1), names, file_, fmt::format("set {}", set.point));
    out.push_back(std::move(set));
  }
  return out;
}

}  // namespace grancal::campaign
