#pragma once
// Physical and numerical constants (SI units throughout grancal).
namespace grancal {
inline constexpr double pi = 3.14159265358979323846;
inline constexpr double standard_gravity = 9.81;  // m/s^2, as in the seed thesis's scripts
}  // namespace grancal
namespace grancal {
// Version of the layout of summary.json, calibration.json and `analyze --json`
// (docs/OUTPUTS.md): raised when a key is renamed, removed or changes meaning.
inline constexpr int output_schema_version = 2;
}  // namespace grancal
