// grancal report DIR: one self-contained HTML page for a run folder or a campaign folder.
#include <cstdio>

#include "commands.hpp"
#include "grancal/report/report.hpp"

namespace grancal::cli {

void add_report_command(CLI::App& app) {
  auto dir = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand("report", "Write DIR/report.html for a run or campaign folder (one self-contained page; docs/REPORTS.md)");
  cmd->add_option("dir", *dir, "run folder (grancal run --out) or campaign folder (grancal calibrate --out)")->required();
  cmd->callback([dir] { std::printf("%s\n", report::write_report(*dir).string().c_str()); });
}

}  // namespace grancal::cli
