// Case files (spec/): parse, write back, parse again.
#include "grancal/spec/case.hpp"
#include "seeds.hpp"

namespace grancal::fuzz {

void fuzz_one(std::string_view input) {
  const spec::CaseSpec c = spec::parse_case(input, "fuzz.toml", {});
  const spec::CaseSpec again = spec::parse_case(spec::to_toml(c), "fuzz-again.toml", {});
  if (!(again == c)) throw std::logic_error("a case does not survive to_toml and parse_case");
}

std::vector<std::string> fuzz_seeds() {
  std::vector<std::string> s = source_files("examples", "-drum.toml");
  for (std::string& f : source_files("tests/cli/run", ".toml")) s.push_back(std::move(f));
  s.push_back(tiny_case);
  return s;
}

}  // namespace grancal::fuzz
