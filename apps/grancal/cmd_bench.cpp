// grancal bench: engine throughput in particle-steps per second on the sugar drum bed, with
// the drum as the analytic cylinder and/or as a triangulated mesh.
#include <cstdio>
#include <fmt/format.h>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "commands.hpp"
#include "grancal/benchmark/drum_bed.hpp"

namespace grancal::cli {
namespace {

struct BenchOptions {
  std::vector<int> particles;
  std::vector<int> threads;
  long steps = 0;  // 0 = about 4e7 particle-steps per case
  bool json = false;
  std::string walls = "both";  // mesh | analytic | both
};

struct WallCase {
  bool mesh;
  const char* name;
};

std::vector<WallCase> wall_cases(const std::string& walls) {
  std::vector<WallCase> cases;
  if (walls == "analytic" || walls == "both") cases.push_back({false, "drum-bed-analytic"});
  if (walls == "mesh" || walls == "both") cases.push_back({true, "drum-bed-mesh"});
  return cases;
}

}  // namespace

void add_bench_command(CLI::App& app) {
  auto opt = std::make_shared<BenchOptions>();
  CLI::App* cmd = app.add_subcommand("bench", "Measure particle-steps per second on a settled sugar bed in a drum at 30 rpm "
                                              "(defaults: N = 5000, 20000, 80000 at 1 and 2 threads, "
                                              "analytic and mesh drum)");
  // ranges: a count below 1 is a typo, not a benchmark (issue "Hostile input")
  cmd->add_option("--particles,-n", opt->particles, "particle counts (repeatable), 1 to 10,000,000")
      ->check(CLI::Range(1, 10'000'000));
  cmd->add_option("--threads,-t", opt->threads, "thread counts (repeatable), 1 to 1024")->check(CLI::Range(1, 1024));
  cmd->add_option("--steps", opt->steps, "timed steps per case, 1 to 1e9 (default: ~4e7 particle-steps)")
      ->check(CLI::Range(1L, 1'000'000'000L));
  cmd->add_option("--walls", opt->walls, "drum walls: the analytic cylinder, a triangle mesh, or both (default)")
      ->check(CLI::IsMember({"mesh", "analytic", "both"}));
  cmd->add_flag("--json", opt->json, "print a JSON list of {particles, threads, particle_steps_per_s, ...}");
  cmd->callback([opt] {
    if (opt->particles.empty()) opt->particles = {5000, 20000, 80000};
    if (opt->threads.empty()) opt->threads = {1, 2};
    nlohmann::json out = nlohmann::json::array();
    if (!opt->json)
      std::printf("sugar drum bed (r 0.53 mm, Hertz + history + EPSD2, mu 0.5, mu_r 1.0, dt 1e-6 s, 30 rpm)\n"
                  "%10s %8s %8s %10s %16s %10s %8s\n", "particles", "threads", "steps", "wall [s]", "particle-steps/s",
                  "contacts/p", "rebuilds");
    for (const WallCase& wc : wall_cases(opt->walls)) {
      if (!opt->json) std::printf("%s\n", wc.name);
      for (int n : opt->particles) {
        DrumBedOptions bo;
        bo.particles = n;
        bo.mesh_walls = wc.mesh;
        DrumBed bed = make_drum_bed(bo);
        for (int t : opt->threads) {
          const long steps = opt->steps > 0 ? opt->steps : std::max(200L, static_cast<long>(4e7 / n));
          const BenchResult r = time_steps(bed, t, steps, 100);
          out.push_back({{"particles", r.particles}, {"threads", r.threads}, {"steps", r.steps}, {"wall_s", r.wall_s},
                         {"particle_steps_per_s", r.particle_steps_per_s},
                         {"contacts_per_particle", r.contacts_per_particle}, {"neighbor_builds", r.neighbor_builds},
                         {"case", wc.name}});
          if (!opt->json)
            std::printf("%10d %8d %8ld %10.3f %16.4g %10.2f %8ld\n", r.particles, r.threads, static_cast<long>(r.steps),
                        r.wall_s, r.particle_steps_per_s, r.contacts_per_particle, static_cast<long>(r.neighbor_builds));
          std::fflush(stdout);
        }
      }
    }
    if (opt->json) std::printf("%s\n", out.dump(2).c_str());
  });
}

}  // namespace grancal::cli
