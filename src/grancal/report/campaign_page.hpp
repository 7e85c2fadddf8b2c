#pragma once
// The page of a campaign folder: angle against speed (runs, measurements with error bars,
// best fit, Table 7's runs, posterior samples when present), maps of the predicted angle and
// of the misfit over the two friction coefficients per speed with the runs marked, the
// acceptable (or credible) region, the identifiability statement, Table 7, the ANOVA tables,
// a sortable table of runs linking to each run's page, and progress and cost. While the
// campaign runs, `grancal calibrate` rewrites it after every finished run (it reloads itself
// every few seconds until the campaign is complete).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "grancal/report/plots.hpp"

namespace grancal::report {

// What only the running campaign knows; `grancal report DIR` reads the rest from the folder.
struct CampaignContext {
  std::vector<Measured> measured;  // the campaign's conditions
  int total = -1;                  // runs planned (-1: unknown)
  bool search = false;             // a surrogate or sequential design: total is its budget
  int running = 0;
  bool complete = false;           // the last rewrite: no reload
  int refresh_s = 10;              // reload interval while not complete
  // While not complete: the analysis of the runs finished so far (campaign::analyse_campaign),
  // shown in place of calibration.json's, which a campaign writes at its end.
  std::optional<nlohmann::json> answer_so_far;
  int answer_so_far_runs = 0;      // the successful runs it was computed from
};

std::string campaign_page_html(const std::filesystem::path& dir, const std::optional<CampaignContext>& context = std::nullopt);

// Writes DIR/report.html atomically (and the page of every finished run folder that lacks
// one, so that the runs table's links resolve); returns its path.
std::filesystem::path write_campaign_page(const std::filesystem::path& dir,
                                          const std::optional<CampaignContext>& context = std::nullopt);

}  // namespace grancal::report
