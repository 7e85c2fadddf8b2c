// grancal: DEM engine and friction calibration for granular materials.
// Exit codes (docs/CLI.md): 0 done; 1 a run failed (lost its particles, runs of a campaign
// failed); 2 bad input (or a run interrupted, resumable); 3 internal error (a bug);
// 4 the machine refused (out of memory, a file system error).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <new>

#include "commands.hpp"
#include "grancal/core/error.hpp"
#include "grancal/core/run_failed.hpp"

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
  grancal::cli::add_photo_command(app);
  grancal::cli::add_report_command(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;  // --help, --version: 0; a malformed command line is bad input
  } catch (const grancal::RunFailed& e) {
    std::fprintf(stderr, "grancal: run failed: %s\n", e.what());
    return 1;
  } catch (const grancal::Error& e) {
    std::fprintf(stderr, "grancal: error: %s\n", e.what());
    return 2;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "grancal: error: out of memory: the case needs more memory than this machine gives it "
                         "(fewer or larger particles, a smaller drum, or fewer runs at once)\n");
    return 4;
  } catch (const std::filesystem::filesystem_error& e) {
    const std::string p1 = e.path1().string(), p2 = e.path2().string();
    std::fprintf(stderr, "grancal: error: %s%s%s%s: %s (check the path, its permissions and the free disk space)\n",
                 p1.empty() ? "file system" : p1.c_str(), p2.empty() ? "" : " -> ", p2.c_str(), "",
                 e.code().message().c_str());
    return 4;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "grancal: internal error (a bug, please report it with the command that gave it): %s\n", e.what());
    return 3;
  }
  return 0;
}
