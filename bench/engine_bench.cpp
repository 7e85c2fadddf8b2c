// Micro-benchmarks of the engine's hot paths on fixed data: one contact-law evaluation, and
// whole steps of the sugar drum bed (the workload of `grancal bench`).
#include <benchmark/benchmark.h>

#include "grancal/benchmark/drum_bed.hpp"
#include "grancal/contact/hertz_mindlin.hpp"
#include "grancal/sim/step.hpp"

namespace {

using namespace grancal;

void BM_ContactLawEpsd2(benchmark::State& st) {
  const Material sugar{"sugar", 1570.0, 4.5e8, 0.252, false};
  const PairConstants pc = make_pair_constants(sugar, sugar, {0.16, 0.5, 1.0});
  contact::Kinematics k{{0.0, 0.0, 1.0}, 1e-6, 0.265e-3, 4.6e-7, 0.53e-3, 0.53e-3, {1e-3, 2e-3, -1e-2}, {1e-4, 0.0, 0.0}, {1.0, 2.0, 0.5}};
  PairHistory h{};
  for (auto _ : st) {
    contact::Result r = contact::hertz_mindlin<RollingModel::epsd2, false>(pc, k, 1e-6, h);
    benchmark::DoNotOptimize(r);
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ContactLawEpsd2);

void BM_DrumBedStep(benchmark::State& st) {
  DrumBedOptions o;
  o.particles = static_cast<int>(st.range(0));
  o.settle_steps = 500;
  DrumBed bed = make_drum_bed(o);
  for (auto _ : st) step(bed.model, bed.state);
  st.counters["particle_steps_per_s"] =
      benchmark::Counter(static_cast<double>(o.particles) * static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DrumBedStep)->Arg(5000)->Arg(20000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
