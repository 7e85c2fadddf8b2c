#pragma once
// Each subcommand lives in its own cmd_<name>.cpp and registers itself on the root app.
// A registration adds the subcommand with its options and a callback that does the work.
#include <CLI/CLI.hpp>

namespace grancal::cli {

void add_probe_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_run_command(CLI::App& app);
void add_mesh_command(CLI::App& app);
void add_calibrate_command(CLI::App& app);
void add_synthetic_run_command(CLI::App& app);
void add_analyze_command(CLI::App& app);
void add_paraview_command(CLI::App& app);
void add_photo_command(CLI::App& app);
void add_report_command(CLI::App& app);

}  // namespace grancal::cli
