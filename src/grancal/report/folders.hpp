#pragma once
// What a folder holds, as the report pages read it: a run folder (summary.json, series.csv,
// case.toml, images, checkpoint.bin, run.log) or a campaign folder (campaign.sqlite,
// calibration.json, runs/). Every file is optional: the pages show what exists and say what
// is missing, so that older folders and failed or interrupted runs still get a page.
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

namespace grancal::report {

enum class FolderKind { run, campaign, neither };

// campaign: holds campaign.sqlite; run: holds summary.json, series.csv, case.toml or
// checkpoint.bin; otherwise neither.
FolderKind folder_kind(const std::filesystem::path& dir);

// A CSV file with a header line, as columns of numbers (empty or unreadable cells are NaN).
struct Columns {
  std::vector<std::string> names;
  std::map<std::string, std::vector<double>> values;
  std::size_t rows = 0;
  const std::vector<double>* find(std::initializer_list<const char*> names) const;
};
// Throws grancal::Error (file, line) on a row with the wrong number of cells.
Columns read_csv_columns(const std::filesystem::path& file);

// nullopt if the file is missing; throws grancal::Error (file and parser message) if it is not JSON.
std::optional<nlohmann::json> read_json_file(const std::filesystem::path& file);
std::optional<std::string> read_text_file(const std::filesystem::path& file);

// The number under the first of `keys` present (dotted paths allowed, "angle_deg.mean"); NaN if none.
double number_at(const nlohmann::json& j, std::initializer_list<const char*> keys);
const nlohmann::json* find_at(const nlohmann::json& j, std::string_view dotted);

}  // namespace grancal::report
