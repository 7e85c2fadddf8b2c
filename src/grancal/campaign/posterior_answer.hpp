#pragma once
// The posterior part of a campaign's answer (calibration/posterior.hpp on the campaign's
// runs): written to calibration.json as analysis.posterior, analysis.posterior_surrogate and
// analysis.identifiability, and printed first on the console. Keys: docs/CALIBRATION.md.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "grancal/campaign/campaign_spec.hpp"
#include "grancal/campaign/store.hpp"

namespace grancal::campaign {

// Readable name of a parameter from its case key ("sliding friction" for ...mu).
std::string parameter_label(const Parameter& p);

// {posterior, posterior_surrogate, identifiability, notes}; runs outside the bounds are left
// out (a note says how many). Throws grancal::Error if no successful run lies inside them.
nlohmann::json posterior_answer(const CampaignSpec& spec, const std::vector<RunRecord>& runs);

// The console lines: MAP, marginal intervals, correlation, region size, LOO coverage, and the
// identifiability sentences.
std::string posterior_table(const CampaignSpec& spec, const nlohmann::json& answer);

// `grancal calibrate --out DIR --credibility name=value,...`: the credibility of a point from
// DIR/calibration.json. Throws grancal::Error for a missing file or posterior, an unknown,
// missing or repeated name, a value that is not a number, or a point outside the bounds.
double credibility_of(const std::filesystem::path& out, const std::string& point);
// The same from a calibration.json document in memory (source names it in messages), e.g. the
// one `--answer-so-far` computes from a store.
double credibility_in(const nlohmann::json& doc, const std::string& source, const std::string& point);

}  // namespace grancal::campaign
