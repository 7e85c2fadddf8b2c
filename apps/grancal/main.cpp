// grancal: DEM engine and friction calibration for granular materials.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>

#include "commands.hpp"
#include "grancal/core/error.hpp"

int main(int argc, char** argv) {
  CLI::App app{"grancal: discrete element simulation and friction calibration of granular materials"};
  app.set_version_flag("--version", std::string("grancal ") + GRANCAL_VERSION);
  app.require_subcommand(1);

  grancal::cli::add_probe_command(app);
  grancal::cli::add_bench_command(app);
  grancal::cli::add_run_command(app);
  grancal::cli::add_mesh_command(app);
  grancal::cli::add_calibrate_command(app);
  grancal::cli::add_synthetic_run_command(app);
  grancal::cli::add_analyze_command(app);
  grancal::cli::add_paraview_command(app);
  grancal::cli::add_report_command(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const grancal::Error& e) {
    std::fprintf(stderr, "grancal: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "grancal: internal error: %s\n", e.what());
    return 3;
  }
  return 0;
}
