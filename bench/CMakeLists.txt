# Engine micro-benchmarks (Google Benchmark) on fixed data; the whole-engine benchmark is
# `grancal bench` (docs/PERFORMANCE.md).
find_package(benchmark REQUIRED)
add_executable(bench_engine engine_bench.cpp)
target_link_libraries(bench_engine PRIVATE grancal_benchmark benchmark::benchmark)
