// libFuzzer entry points for a target of fuzz_target.hpp. With GRANCAL_FUZZ_SEEDS=DIR set,
// the first call writes the target's seeds into DIR (scripts/fuzz.sh builds the corpus so).
#include <cstdint>
#include <cstdlib>
#include <fstream>

#include "fuzz_target.hpp"
#include "grancal/core/error.hpp"
#include "grancal/core/log.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  grancal::log::set_level(grancal::log::Level::error);
  if (const char* dir = std::getenv("GRANCAL_FUZZ_SEEDS")) {
    std::filesystem::create_directories(dir);
    int k = 0;
    for (const std::string& s : grancal::fuzz::fuzz_seeds())
      std::ofstream(std::filesystem::path(dir) / ("seed-" + std::to_string(k++)), std::ios::binary) << s;
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    grancal::fuzz::fuzz_one(std::string_view(reinterpret_cast<const char*>(data), size));
  } catch (const grancal::Error&) {
    // a refusal with a message: what the reader should do
  }
  return 0;
}
