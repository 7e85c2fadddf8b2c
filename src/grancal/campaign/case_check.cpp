#include "grancal/campaign/case_check.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "grancal/core/error.hpp"
#include "grancal/spec/case.hpp"

namespace grancal::campaign {
namespace {

std::vector<std::string> settings(const CampaignSpec& spec, bool high, double rpm) {
  std::vector<std::string> out;
  for (const Parameter& p : spec.parameters) {
    const std::string value = fmt::format("{}", high ? p.hi : p.lo);
    out.push_back(p.key + "=" + value);
    for (const std::string& k : p.tied) out.push_back(k + "=" + value);
  }
  out.push_back(spec.experiment.speed_key + "=" + fmt::format("{}", rpm));
  return out;
}

}  // namespace

void check_case_keys(const CampaignSpec& spec) {
  if (!spec.base_case) return;
  const SourceLocation campaign{spec.file.string(), 0, 0};
  const spec::CaseSpec base = [&] {
    try {
      return spec::load_case(*spec.base_case);
    } catch (const Error& e) {
      throw InputError(campaign, fmt::format("base case '{}' cannot be read: {}", spec.base_case->string(), e.what()));
    }
  }();
  const std::vector<std::string> keys = spec::valid_keys(base);
  auto known = [&](const std::string& k) { return std::binary_search(keys.begin(), keys.end(), k); };
  for (const Parameter& p : spec.parameters) {
    std::vector<std::string> all{p.key};
    all.insert(all.end(), p.tied.begin(), p.tied.end());
    for (const std::string& k : all)
      if (!known(k))
        throw InputError(campaign, fmt::format("parameter '{}': the base case '{}' has no key '{}'", p.name,
                                               spec.base_case->string(), k));
  }
  if (!known(spec.experiment.speed_key))
    throw InputError(campaign, fmt::format("the base case has no drum speed key '{}' (experiment.speed_key)", spec.experiment.speed_key));
  for (const Condition& c : spec.conditions) {
    for (bool high : {false, true}) {
      try {
        spec::load_case(*spec.base_case, settings(spec, high, c.rpm));
      } catch (const Error& e) {
        throw InputError(campaign, fmt::format("the base case refuses the {} levels at {} rpm: {}", high ? "highest" : "lowest",
                                               c.rpm, e.what()));
      }
    }
  }
}

}  // namespace grancal::campaign
