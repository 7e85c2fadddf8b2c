#pragma once
// The answer of a campaign: grancal::calibration::analyse() on the finished runs, written
// to DIR/calibration.json, the runs as DIR/runs.csv, and a readable console table
// (per-condition best fits in the thesis's Table 7 layout, the best single parameter set,
// the acceptable region).
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "grancal/campaign/campaign_spec.hpp"
#include "grancal/campaign/store.hpp"

namespace grancal::campaign {

// runs.csv: one row per run, parameters as named columns.
std::string runs_csv(const CampaignSpec& spec, const std::vector<RunRecord>& runs);

// Calls analyse() on the successful runs; throws grancal::Error if none succeeded.
nlohmann::json analyse_campaign(const CampaignSpec& spec, const std::vector<RunRecord>& runs);

// The console summary of an analysis (Table 7 layout first).
std::string answer_table(const CampaignSpec& spec, const nlohmann::json& analysis);

// The calibration.json document (the campaign's description and its analysis), written nowhere.
nlohmann::json answer_document(const CampaignSpec& spec, const std::vector<RunRecord>& runs);

// Writes runs.csv and calibration.json (atomically) into out and returns the analysis.
nlohmann::json write_answer(const CampaignSpec& spec, const std::vector<RunRecord>& runs, const std::filesystem::path& out);

}  // namespace grancal::campaign
