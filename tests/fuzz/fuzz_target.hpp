#pragma once
// One fuzz target per reader (issue #16). A target defines fuzz_one(), which feeds one input
// to the reader, and fuzz_seeds(), well-formed inputs to start from. A reader may refuse an
// input only with grancal::Error; anything else (another exception, a crash, a sanitizer
// report, a hang) is a finding.
//
// Two drivers run the targets: libfuzzer_main.cpp (clang -fsanitize=fuzzer, scripts/fuzz.sh)
// and replay_main.cpp (the test build: seeds plus seeded mutations, seconds per target, in
// ctest under the label `fuzz`).
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <unistd.h>
#include <vector>

namespace grancal::fuzz {

void fuzz_one(std::string_view input);
std::vector<std::string> fuzz_seeds();

// The input as a file, for readers that take a path: one file per process and name.
inline std::filesystem::path as_file(std::string_view input, const std::string& name) {
  const auto p = std::filesystem::temp_directory_path() / ("grancal-fuzz-" + std::to_string(::getpid()) + "-" + name);
  std::ofstream(p, std::ios::binary | std::ios::trunc).write(input.data(), static_cast<std::streamsize>(input.size()));
  return p;
}

inline std::string read_bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace grancal::fuzz
