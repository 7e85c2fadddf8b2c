#include "grancal/report/folders.hpp"

#include <cmath>
#include <cstdlib>
#include <fmt/format.h>
#include <fstream>
#include <sstream>

#include "grancal/core/error.hpp"

namespace grancal::report {

FolderKind folder_kind(const std::filesystem::path& dir) {
  namespace fs = std::filesystem;
  if (!fs::is_directory(dir)) return FolderKind::neither;
  if (fs::exists(dir / "campaign.sqlite")) return FolderKind::campaign;
  for (const char* f : {"summary.json", "series.csv", "case.toml", "checkpoint.bin"})
    if (fs::exists(dir / f)) return FolderKind::run;
  return FolderKind::neither;
}

const std::vector<double>* Columns::find(std::initializer_list<const char*> keys) const {
  for (const char* k : keys) {
    auto it = values.find(k);
    if (it != values.end()) return &it->second;
  }
  return nullptr;
}

namespace {

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') cell += '"', ++i;
      else if (c == '"') quoted = false;
      else cell += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.push_back(cell);
      cell.clear();
    } else if (c != '\r') {
      cell += c;
    }
  }
  cells.push_back(cell);
  return cells;
}

double parse_number(const std::string& s) {
  if (s.empty()) return std::nan("");
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  return end != nullptr && *end == '\0' ? v : std::nan("");
}

}  // namespace

Columns read_csv_columns(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw Error(file.string() + ": cannot read");
  Columns c;
  std::string line;
  if (!std::getline(in, line)) throw Error(file.string() + ": empty (expected a header line)");
  c.names = split_csv_line(line);
  for (const std::string& n : c.names) c.values[n];
  int number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    const std::vector<std::string> cells = split_csv_line(line);
    if (cells.size() != c.names.size())
      throw Error(fmt::format("{}:{}: {} cells, expected {} (the header's)", file.string(), number, cells.size(), c.names.size()));
    for (std::size_t k = 0; k < cells.size(); ++k) c.values[c.names[k]].push_back(parse_number(cells[k]));
    ++c.rows;
  }
  return c;
}

std::optional<std::string> read_text_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::optional<nlohmann::json> read_json_file(const std::filesystem::path& file) {
  const std::optional<std::string> text = read_text_file(file);
  if (!text) return std::nullopt;
  try {
    return nlohmann::json::parse(*text);
  } catch (const nlohmann::json::exception& e) {
    throw Error(file.string() + ": not valid JSON: " + e.what());
  }
}

const nlohmann::json* find_at(const nlohmann::json& j, std::string_view dotted) {
  const nlohmann::json* cur = &j;
  while (!dotted.empty()) {
    const auto dot = dotted.find('.');
    const std::string key(dotted.substr(0, dot));
    if (!cur->is_object() || !cur->contains(key)) return nullptr;
    cur = &(*cur)[key];
    dotted = dot == std::string_view::npos ? std::string_view() : dotted.substr(dot + 1);
  }
  return cur;
}

double number_at(const nlohmann::json& j, std::initializer_list<const char*> keys) {
  for (const char* k : keys) {
    const nlohmann::json* v = find_at(j, k);
    if (v != nullptr && v->is_number()) return v->get<double>();
  }
  return std::nan("");
}

}  // namespace grancal::report
