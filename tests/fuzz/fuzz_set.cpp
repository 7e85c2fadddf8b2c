// --set overrides (spec/overrides): the input, split at NUL bytes, as overrides of the tiny case.
#include "grancal/spec/case.hpp"
#include "seeds.hpp"

namespace grancal::fuzz {

void fuzz_one(std::string_view input) {
  std::vector<std::string> overrides;
  std::size_t start = 0;
  for (;;) {
    const std::size_t nul = input.find('\0', start);
    overrides.emplace_back(input.substr(start, nul == std::string_view::npos ? std::string_view::npos : nul - start));
    if (nul == std::string_view::npos) break;
    start = nul + 1;
  }
  const spec::CaseSpec c = spec::parse_case(tiny_case, "tiny.toml", overrides);
  (void)spec::to_toml(c);
}

std::vector<std::string> fuzz_seeds() {
  using namespace std::string_literals;
  return {"materials.pair.particle.particle.mu=0.75", "rotation.speed_rpm=20"s + '\0' + "rotation.duration_s=1",
          "materials.pair.wall.particle.mu_r=0.1", "particles.radius_m=\"big\"", "drum.mesh[0].file=\"a.stl\"",
          "fill.arrangement=segregated_halves", "gravity.acceleration_m_s2=[0, 0, -9.81]", "output.images=true"};
}

}  // namespace grancal::fuzz
