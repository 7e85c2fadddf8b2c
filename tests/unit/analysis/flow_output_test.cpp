// The measurement's outputs: the angle series file reads back to the same summary, bit
// for bit; the JSON keys are those of docs/OUTPUTS.md; unknown drum speed gives no Froude.
#include "grancal/analysis/flow_output.hpp"

#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <unistd.h>

#include "grancal/core/error.hpp"
#include "synthetic_bed.hpp"

namespace grancal::analysis {
namespace {

namespace fs = std::filesystem;

fs::path temp_file(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("grancal_flow_output_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

FlowAnalyzer analyzer_with_samples(double rpm) {
  FlowSettings cfg;
  cfg.rpm = rpm;
  testing::BedSpec spec;
  FlowAnalyzer a(testing::geometry_of(spec), cfg);
  for (int k = 0; k < 14; ++k) {
    testing::BedSpec b;
    b.surface = testing::inclined_surface(30.0 + 0.37 * (k % 5), b.drum_radius);
    io::Snapshot s = testing::make_bed(b);
    s.time = 0.01 * k;
    a.add(s);
  }
  return a;
}

TEST(FlowOutput, AngleSeriesReadsBackToTheSameSummary) {
  const FlowAnalyzer a = analyzer_with_samples(5);
  const fs::path file = temp_file("angle.csv");
  write_flow_series(file, a.samples());
  const std::vector<FlowSample> back = read_flow_series(file);
  ASSERT_EQ(back.size(), a.samples().size());
  FlowSettings cfg;
  cfg.rpm = 5;
  FlowAnalyzer b(testing::geometry_of(testing::BedSpec{}), cfg);
  b.restore(back);
  const nlohmann::json ja = measurement_json(a.summary(), "+x"), jb = measurement_json(b.summary(), "+x");
  EXPECT_EQ(ja, jb);  // every number bit for bit
  EXPECT_EQ(back[3].angle.fit.slope, a.samples()[3].angle.fit.slope);
  EXPECT_EQ(back[3].angle.high_side, a.samples()[3].angle.high_side);
}

TEST(FlowOutput, JsonKeysAndNoFroudeWithoutSpeed) {
  const nlohmann::json j = measurement_json(analyzer_with_samples(0).summary(), "+x");
  for (const char* key : {"angle_deg", "window", "steady", "steady_from_s", "samples_total", "rise_end_s", "first_avalanche_s",
                          "high_side", "regime", "froude", "mean_particle_speed_m_s", "features"})
    EXPECT_TRUE(j.contains(key)) << key;
  for (const char* key : {"mean", "std", "stderr", "samples", "block_size", "cycles", "upper", "lower", "upper_lower_mean"})
    EXPECT_TRUE(j["angle_deg"].contains(key)) << key;
  for (const char* key : {"rule", "from_s", "to_s", "samples", "note"}) EXPECT_TRUE(j["window"].contains(key)) << key;
  EXPECT_TRUE(j["froude"].is_null());
  EXPECT_TRUE(j["features"]["wall_slip"].is_null());
  const std::string text = measurement_text(analyzer_with_samples(0).summary(), "+x");
  EXPECT_EQ(text.find("nan"), std::string::npos) << text;
  EXPECT_EQ(text.find("(Froude "), std::string::npos) << text;  // no Froude number, only the note that it is unknown
  EXPECT_NE(text.find("dynamic angle of repose"), std::string::npos) << text;
}

TEST(FlowOutput, MalformedSeriesNamesFileLineAndColumn) {
  const fs::path file = temp_file("bad.csv");
  const FlowAnalyzer a = analyzer_with_samples(5);
  write_flow_series(file, a.samples());
  std::string text;
  {
    std::ifstream in(file);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  const std::size_t line3 = text.find('\n', text.find('\n', text.find('\n') + 1) + 1) + 1;  // start of line 4
  text.replace(line3, 3, "abc");
  std::ofstream(file) << text;
  try {
    read_flow_series(file);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(e.where().line, 4);
    EXPECT_NE(std::string(e.what()).find("time_s"), std::string::npos) << e.what();
  }
  std::ofstream(file) << "time_s,angle_deg\n0,30\n";
  EXPECT_THROW(read_flow_series(file), InputError);  // not every column
}

}  // namespace
}  // namespace grancal::analysis
