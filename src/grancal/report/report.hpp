#pragma once
// `grancal report DIR`: DIR/report.html for a run folder or a campaign folder (run_page.hpp,
// campaign_page.hpp). One self-contained file: scripts, styles, data and images inlined; it
// opens from disk with no network.
#include <filesystem>

namespace grancal::report {

// Writes DIR/report.html and returns its path. Throws grancal::Error if DIR is neither a
// run folder nor a campaign folder (saying what either would hold).
std::filesystem::path write_report(const std::filesystem::path& dir);

}  // namespace grancal::report
