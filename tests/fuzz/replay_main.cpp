// The short fuzz of ctest: each seed of the target, then seeded mutations of the seeds
// (truncations, byte flips, inserted and repeated runs of bytes), and any files named on
// the command line (reproducers of past findings). An input may be refused only with
// grancal::Error; any other exception fails the test (and the sanitizer build catches
// memory errors). Usage: <target> [--mutations N] [FILE...]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <random>
#include <string>
#include <typeinfo>

#include "fuzz_target.hpp"
#include "grancal/core/error.hpp"
#include "grancal/core/log.hpp"

namespace {

std::string mutate(const std::string& seed, std::mt19937_64& rng) {
  std::string s = seed;
  const auto pick = [&](std::size_t n) { return n == 0 ? std::size_t{0} : static_cast<std::size_t>(rng() % n); };
  const int edits = 1 + static_cast<int>(rng() % 4);
  for (int e = 0; e < edits; ++e) {
    switch (rng() % 5) {
      case 0: s.resize(pick(s.size() + 1)); break;                                  // truncate
      case 1: if (!s.empty()) s[pick(s.size())] ^= static_cast<char>(1 << (rng() % 8)); break;  // flip a bit
      case 2: if (!s.empty()) s[pick(s.size())] = static_cast<char>(rng()); break;   // random byte
      case 3: {                                                                     // repeat a run
        const std::size_t at = pick(s.size()), len = std::min<std::size_t>(pick(64) + 1, s.size() - at);
        const std::string run = s.substr(at, len);
        for (int k = static_cast<int>(rng() % 8); k >= 0; --k) s.insert(at, run);
        break;
      }
      default: {                                                                    // interesting bytes
        static const char* const words[] = {"0", "-1", "1e308", "nan", "inf", "4294967295", "18446744073709551615",
                                            "\xff\xff\xff\xff\xff\xff\xff\x7f", "\n", "[", "<", "\"", "=", "#"};
        s.insert(pick(s.size() + 1), words[rng() % (sizeof words / sizeof *words)]);
      }
    }
  }
  return s;
}

bool feed(const std::string& input, const std::string& what) {
  try {
    grancal::fuzz::fuzz_one(input);
  } catch (const grancal::Error&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "FAIL: %s: %s escaped as %s\n", what.c_str(), e.what(), typeid(e).name());
    return false;
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  grancal::log::set_level(grancal::log::Level::error);
  int mutations = 2000;
  std::vector<std::string> files;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--mutations") == 0 && i + 1 < argc) mutations = std::atoi(argv[++i]);
    else files.emplace_back(argv[i]);
  }
  const std::vector<std::string> seeds = grancal::fuzz::fuzz_seeds();
  bool ok = !seeds.empty();
  for (std::size_t k = 0; k < seeds.size(); ++k) ok = feed(seeds[k], "seed " + std::to_string(k)) && ok;
  for (const std::string& f : files) ok = feed(grancal::fuzz::read_bytes(f), f) && ok;
  std::mt19937_64 rng(16);
  for (int m = 0; m < mutations; ++m) {
    const std::string input = mutate(seeds[static_cast<std::size_t>(m) % seeds.size()], rng);
    if (!feed(input, "mutation " + std::to_string(m))) {
      const std::string path = "fuzz-failure-" + std::to_string(m);
      std::FILE* out = std::fopen(path.c_str(), "wb");
      if (out) { std::fwrite(input.data(), 1, input.size(), out); std::fclose(out); }
      std::fprintf(stderr, "  input written to %s\n", path.c_str());
      ok = false;
    }
  }
  std::printf("%s: %zu seeds, %zu files, %d mutations\n", ok ? "PASS" : "FAIL", seeds.size(), files.size(), mutations);
  return ok ? 0 : 1;
}
