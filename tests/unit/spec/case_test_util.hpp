#pragma once
// Shared helpers of the spec tests: a minimal valid case whose line numbers the error tests
// refer to, line edits on it, and an expectation on InputError's location and message.
#include <filesystem>
#include <gtest/gtest.h>
#include <sstream>
#include <string>
#include <vector>

#include "grancal/spec/case.hpp"

namespace grancal::spec::testing {

// Line numbers matter: the tests below cite them.
inline const std::string minimal_case =
    "[drum]\n"                            // 1
    "inner_diameter_m = 0.048\n"          // 2
    "depth_m = 0.025\n"                   // 3
    "\n"                                  // 4
    "[materials.types.particle]\n"        // 5
    "kind = \"particle\"\n"               // 6
    "density_kg_m3 = 1570.0\n"            // 7
    "youngs_modulus_pa = 4.5e8\n"         // 8
    "poisson_ratio = 0.252\n"             // 9
    "\n"                                  // 10
    "[materials.types.wall]\n"            // 11
    "kind = \"wall\"\n"                   // 12
    "youngs_modulus_pa = 4.5e8\n"         // 13
    "poisson_ratio = 0.252\n"             // 14
    "\n"                                  // 15
    "[materials.pair.particle.particle]\n"  // 16
    "restitution = 0.16\n"                // 17
    "mu = 0.5\n"                          // 18
    "mu_r = 1.0\n"                        // 19
    "\n"                                  // 20
    "[materials.pair.particle.wall]\n"    // 21
    "restitution = 0.16\n"                // 22
    "mu = 0.5\n"                          // 23
    "mu_r = 0.0\n"                        // 24
    "\n"                                  // 25
    "[particles]\n"                       // 26
    "radius_m = 0.00053\n"                // 27
    "\n"                                  // 28
    "[fill]\n"                            // 29
    "fill_fraction = 0.3\n"               // 30
    "\n"                                  // 31
    "[rotation]\n"                        // 32
    "speed_rpm = 30\n"                    // 33
    "duration_s = 1.5\n"                  // 34
    "\n"                                  // 35
    "[timestep]\n"                        // 36
    "dt_s = 1e-6\n"                       // 37
    "\n"                                  // 38
    "[settling]\n"                        // 39
    "ke_per_particle_j = 5e-13\n";        // 40

inline std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

inline std::string join_lines(const std::vector<std::string>& lines) {
  std::string s;
  for (const auto& l : lines) s += l + "\n";
  return s;
}

// minimal_case with line `line` (1-based) replaced by `text` (which may hold several lines).
inline std::string replace_line(int line, const std::string& text, const std::string& base = minimal_case) {
  auto lines = split_lines(base);
  lines.at(static_cast<std::size_t>(line - 1)) = text;
  return join_lines(lines);
}

// minimal_case with `text` inserted after line `line` (0 = at the top).
inline std::string insert_after(int line, const std::string& text, const std::string& base = minimal_case) {
  auto lines = split_lines(base);
  lines.insert(lines.begin() + line, text);
  return join_lines(lines);
}

// Runs parse_case and expects an InputError at `line` (and `column` when > 0) whose message
// contains `needle`.
inline void expect_error_at(const std::string& text, int line, int column, const std::string& needle,
                            const std::vector<std::string>& overrides = {}) {
  try {
    parse_case(text, "case.toml", overrides);
    ADD_FAILURE() << "expected an InputError containing '" << needle << "'";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, line) << e.what();
    if (column > 0) {
      EXPECT_EQ(e.where().column, column) << e.what();
    }
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    if (line > 0) {
      EXPECT_EQ(e.where().file, "case.toml") << e.what();
    }
  }
}

// Expects an InputError naming the override (its location is the override text).
inline void expect_override_error(const std::string& text, const std::vector<std::string>& overrides,
                                  const std::string& override_text, const std::string& needle) {
  try {
    parse_case(text, "case.toml", overrides);
    ADD_FAILURE() << "expected an InputError containing '" << needle << "'";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().file, "--set " + override_text) << e.what();
    EXPECT_EQ(e.where().line, 0) << e.what();
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

inline std::filesystem::path examples_dir() {
  return std::filesystem::path(__FILE__).parent_path() / ".." / ".." / ".." / "examples";
}

}  // namespace grancal::spec::testing
