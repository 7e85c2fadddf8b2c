#pragma once
// The page of one run folder: the case, the angle against time with its steady window and
// mean +- s.e. band, kinetic energy and drive torque, the snapshot and other pictures, the
// regime and the features that decided it, cost, lost particles and warnings. A run that
// failed or was interrupted gets a page that says so and shows what exists.
#include <filesystem>
#include <string>

namespace grancal::report {

// A run folder inside a campaign (CAMPAIGN/runs/run_NNNN) links back to the campaign's page.
struct RunPageOptions {
  std::string failure;  // why the run failed, when the caller knows ("" = read the folder)
};

std::string run_page_html(const std::filesystem::path& dir, const RunPageOptions& options = {});

// Writes DIR/report.html atomically and returns its path.
std::filesystem::path write_run_page(const std::filesystem::path& dir, const RunPageOptions& options = {});

}  // namespace grancal::report
