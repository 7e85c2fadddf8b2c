#pragma once
// A rotating-drum run: phases fill, settle, ramp + rotate; outputs in a run folder
// (summary.json, series.csv, VTK files with a .pvd collection, snapshot.png, case.toml);
// checkpoints on request (Ctrl-C) and periodically, resumable to the same result.
#include <cstdint>
#include <filesystem>
#include <istream>
#include <optional>
#include <string>

#include "grancal/drum/setup.hpp"

namespace grancal::drum {

struct RunOptions {
  std::filesystem::path out_dir = "out";
  int threads = 0;                           // 0 = OpenMP default
  std::optional<std::filesystem::path> from_bed;  // start from a settled bed (skip fill + settle)
  bool settle_only = false;                  // stop after settling, write settled_bed.bin
  double early_stop_stderr_deg = 0.0;        // > 0 overrides the case's early stop target
  bool progress = true;                      // progress bar on a terminal, log lines otherwise
  double checkpoint_every_s = 300.0;         // wall-clock seconds between periodic checkpoints (0 = off)
  bool resume = false;                       // continue from out_dir/checkpoint.bin
};

struct RunResult {
  bool interrupted = false;   // stopped by Ctrl-C: a checkpoint was written
  std::filesystem::path summary;
  std::int64_t particles_left = -1;  // in the drum at the end (-1: interrupted)
};

// Runs the case. Throws grancal::InputError / Error with context on bad input.
RunResult run_drum(const DrumSetup& setup, const RunOptions& options);

// Asks a running run_drum to checkpoint and return (async-signal-safe).
void request_stop();

// Reads a run's checkpoint.bin from `in` exactly as --resume does and throws grancal::Error
// naming `name` for any damage (wrong case, bad counters, an engine state that does not fit
// the case, truncation, a bad checksum); uses and writes nothing. For the fuzz target.
void check_run_checkpoint(std::istream& in, const std::string& name, const DrumSetup& setup);

}  // namespace grancal::drum
