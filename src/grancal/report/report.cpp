#include "grancal/report/report.hpp"

#include "grancal/core/error.hpp"
#include "grancal/report/campaign_page.hpp"
#include "grancal/report/folders.hpp"
#include "grancal/report/run_page.hpp"

namespace grancal::report {

std::filesystem::path write_report(const std::filesystem::path& dir) {
  if (!std::filesystem::is_directory(dir)) throw Error("report: '" + dir.string() + "' is not a folder");
  switch (folder_kind(dir)) {
    case FolderKind::run: return write_run_page(dir);
    case FolderKind::campaign: return write_campaign_page(dir);
    case FolderKind::neither: break;
  }
  throw Error("report: '" + dir.string() +
              "' is neither a run folder (summary.json, series.csv, case.toml or checkpoint.bin, written by grancal run) "
              "nor a campaign folder (campaign.sqlite, written by grancal calibrate)");
}

}  // namespace grancal::report
