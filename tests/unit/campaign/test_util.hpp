#pragma once
// Helpers for the campaign tests: a scratch folder and campaign files written inline.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace grancal::campaign::test {

// A fresh folder under the system temp directory, removed at scope exit.
class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name)
      : path_(std::filesystem::temp_directory_path() / ("grancal-campaign-" + name + "-" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() { std::filesystem::remove_all(path_); }
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    std::ofstream(path_ / name) << text;
    return path_ / name;
  }

 private:
  std::filesystem::path path_;
};

// A synthetic 5x5 full factorial over two speeds, with measurements.
inline std::string synthetic_campaign(const std::string& extra = "") {
  return R"(
[campaign]
name = "unit"
seed = 3

[experiment]
kind = "synthetic"
[experiment.synthetic]
angle = "20 + 15*static + 5*rolling + 0.1*rpm"
noise_deg = 0.1
duration_s = [0.0, 0.0]

[[parameter]]
name = "rolling"
key = "materials.pair.particle.particle.mu_r"
tied = ["materials.pair.particle.wall.mu_r"]
levels = [0, 0.25, 0.5, 0.75, 1.0]

[[parameter]]
name = "static"
key = "materials.pair.particle.particle.mu"
levels = [0, 0.25, 0.5, 0.75, 1.0]

[[condition]]
rpm = 10
angle_deg = 33.0
uncertainty_deg = 0.5

[[condition]]
rpm = 20
angle_deg = 34.0
uncertainty_deg = 0.5
)" + extra;
}

// The same campaign as a drum experiment (base_case "case.toml", not read when loading),
// with `condition_extra` added to the first condition's keys.
inline std::string drum_campaign(const std::string& condition_extra = "", const std::string& extra = "") {
  std::string text = synthetic_campaign(extra);
  text.replace(text.find("kind = \"synthetic\""), 18, "kind = \"drum\"");
  text.erase(text.find("[experiment.synthetic]"), text.find("[[parameter]]") - text.find("[experiment.synthetic]"));
  text.replace(text.find("seed = 3"), 8, "seed = 3\nbase_case = \"case.toml\"");
  text.replace(text.find("angle_deg = 33.0"), 16, "angle_deg = 33.0\n" + condition_extra);
  return text;
}

}  // namespace grancal::campaign::test
