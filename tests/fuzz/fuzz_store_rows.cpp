// Campaign database rows (campaign/store): the input's first line as the parameter_names
// meta row, the rest as a run's parameters column, as a damaged or hand-edited database
// holds them; then the runs are read back.
#include <sqlite3.h>

#include "grancal/campaign/store.hpp"
#include "seeds.hpp"

namespace grancal::fuzz {
namespace {

const std::filesystem::path& database() {
  static const std::filesystem::path file = [] {
    const auto f = std::filesystem::temp_directory_path() / ("grancal-fuzz-" + std::to_string(::getpid()) + ".sqlite");
    std::filesystem::remove(f);
    campaign::Store s = campaign::Store::create(f, "fuzz", "abc", {"rolling", "static"});
    campaign::RunRecord r;
    r.run = 1;
    r.params = {0.5, 0.5};
    r.status = "ok";
    s.record(r);
    return f;
  }();
  return file;
}

void set(sqlite3* db, const char* sql, const std::string& value) {
  sqlite3_stmt* st = nullptr;
  sqlite3_prepare_v2(db, sql, -1, &st, nullptr);
  sqlite3_bind_text(st, 1, value.data(), static_cast<int>(value.size()), SQLITE_TRANSIENT);
  sqlite3_step(st);
  sqlite3_finalize(st);
}

}  // namespace

void fuzz_one(std::string_view input) {
  const std::size_t nl = input.find('\n');
  const std::string names(input.substr(0, nl)), params(nl == std::string_view::npos ? "" : input.substr(nl + 1));
  sqlite3* db = nullptr;
  sqlite3_open(database().c_str(), &db);
  set(db, "UPDATE meta SET value = ?1 WHERE key = 'parameter_names'", names);
  set(db, "UPDATE runs SET parameters = ?1 WHERE run = 1", params);
  sqlite3_close(db);
  (void)campaign::Store::open_for_resume(database(), "abc").runs();
}

std::vector<std::string> fuzz_seeds() {
  return {"[\"rolling\",\"static\"]\n{\"rolling\":0.5,\"static\":0.5}", "[\"a\"]\n{}", "[]\n{\"x\":[1,2]}"};
}

}  // namespace grancal::fuzz
