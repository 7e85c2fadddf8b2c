// Campaign files (campaign/campaign_spec).
#include "grancal/campaign/campaign_spec.hpp"
#include "seeds.hpp"

namespace grancal::fuzz {

void fuzz_one(std::string_view input) {
  const campaign::CampaignSpec c = campaign::load_campaign(as_file(input, "campaign.toml"));
  (void)campaign::definition_hash(c);
}

std::vector<std::string> fuzz_seeds() {
  std::vector<std::string> s = source_files("examples", "-calibration.toml");
  for (std::string& f : source_files("tests/cli/calibrate", ".toml")) s.push_back(std::move(f));
  s.push_back("[campaign]\nname = \"x\"\nbase_case = \"c.toml\"\n[experiment]\nkind = \"drum\"\n[[parameter]]\nname = \"mu\"\n"
              "key = \"materials.pair.particle.particle.mu\"\nlevels = [0.2, 0.5]\n[design]\nkind = \"full_factorial\"\n"
              "[[condition]]\nrpm = 20\nangle_deg = 40\nuncertainty_deg = 1\n");
  return s;
}

}  // namespace grancal::fuzz
