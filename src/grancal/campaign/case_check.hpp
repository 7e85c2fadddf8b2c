#pragma once
// The check made before any run: the base case accepts every parameter key, its tied keys
// and the speed key, with the design's extreme levels and every speed. It goes through the
// case parser (grancal::spec::load_case), so an unknown key or a value outside what the
// case allows is refused exactly as `grancal run --set` would refuse it.
#include "grancal/campaign/campaign_spec.hpp"

namespace grancal::campaign {

// Does nothing for a campaign without a base case (a synthetic one). Throws
// grancal::InputError naming the campaign file and the refused setting.
void check_case_keys(const CampaignSpec& spec);

}  // namespace grancal::campaign
