#pragma once
// Helpers for the report tests: a scratch folder, files written inline, and the plot specs
// read back out of a rendered page.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

namespace grancal::report::test {

class ScratchDir {
 public:
  explicit ScratchDir(const std::string& name)
      : path_(std::filesystem::temp_directory_path() / ("grancal-report-" + name + "-" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() { std::filesystem::remove_all(path_); }
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    const auto p = path_ / name;
    std::filesystem::create_directories(p.parent_path());
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }

 private:
  std::filesystem::path path_;
};

// The page's plot specs (the JSON in <script id="grancal-plots">), '<' escapes undone by the parser.
inline nlohmann::json plots_of(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"grancal-plots\">";
  const auto a = html.find(open);
  if (a == std::string::npos) return nullptr;
  const auto b = html.find("</script>", a);
  return nlohmann::json::parse(html.substr(a + open.size(), b - a - open.size()));
}

// The values of the named layer of a plot spec (empty if there is no such layer).
inline nlohmann::json layer_values(const nlohmann::json& spec, const std::string& name) {
  for (const auto& l : spec.value("layer", nlohmann::json::array()))
    if (l.value("name", "") == name) return l["data"]["values"];
  return nlohmann::json::array();
}

}  // namespace grancal::report::test
