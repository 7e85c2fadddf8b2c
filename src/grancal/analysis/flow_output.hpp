#pragma once
// The drum measurement written out, one set of names for every place that shows it
// (docs/OUTPUTS.md, docs/MEASUREMENT.md):
//  - measurement_json: the keys that summary.json and `grancal analyze --json` share;
//  - headline_line / measurement_text: the console's and analyze's text;
//  - the angle series (angle.csv of a run, `analyze --series`): one row per measured
//    snapshot, every field a summary needs, written at full precision so that reading it
//    back (read_flow_series, then FlowAnalyzer::restore) gives the run's numbers bit for bit.
#include <filesystem>
#include <nlohmann/json.hpp>
#include <span>
#include <string>
#include <vector>

#include "grancal/analysis/flow_analyzer.hpp"

namespace grancal::analysis {

// high_side: a direction name for the side where the surface is high (e.g. "+x").
nlohmann::json measurement_json(const FlowSummary& summary, const std::string& high_side);

// "dynamic angle of repose 47.50 +- 0.21 deg (line fit, 137 samples from 0.63 to 2.00 s, steady)"
std::string headline_line(const FlowSummary& summary);
// The headline line, then upper / lower, regime (Froude only with a known speed), first
// avalanche and features; lines end with '\n'.
std::string measurement_text(const FlowSummary& summary, const std::string& high_side);

// "+x", "-z", or "(0.707, 0.000, 0.707)".
std::string direction_name(const Vec3& direction);

void write_flow_series(const std::filesystem::path& path, std::span<const FlowSample> samples);
// Throws grancal::InputError (file, line, what was expected) for a malformed file.
std::vector<FlowSample> read_flow_series(const std::filesystem::path& path);

}  // namespace grancal::analysis
