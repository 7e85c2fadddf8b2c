#!/usr/bin/env bash
# Builds the libFuzzer targets of tests/fuzz with clang 14 (AddressSanitizer and
# UndefinedBehaviorSanitizer) in build-fuzz/ and fuzzes each for SECONDS (default 600) or
# 10 M executions, whichever comes first, one after the other, seeded with the repository's examples and the targets' own seeds; the
# corpora grow in build-fuzz/corpus/<target>. A finding stops the script and leaves the
# reproducer (crash-*, leak-*, timeout-*, oom-*) in build-fuzz/. Figures: docs/RELIABILITY.md.
# Usage: scripts/fuzz.sh [SECONDS] [TARGET...]     e.g. scripts/fuzz.sh 60 bed checkpoint
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-600}; shift || true
GRANCAL_EXTRA_PACKAGES="clang-14 libclang-rt-14-dev libomp-14-dev" bash scripts/deps.sh
CC=clang-14 CXX=clang++-14 cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGRANCAL_FUZZ=ON \
  -DGRANCAL_NATIVE=OFF -DGRANCAL_BUILD_TESTS=OFF >/dev/null
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  for f in tests/fuzz/fuzz_*.cpp; do t=$(basename "$f" .cpp); targets+=("${t#fuzz_}"); done
fi
cmake --build build-fuzz -j"$(nproc)" --target "${targets[@]/#/fuzz_}"
cd build-fuzz
for t in "${targets[@]}"; do
  mkdir -p "corpus/$t"
  GRANCAL_FUZZ_SEEDS="corpus/$t" tests/fuzz/"fuzz_$t" -runs=0 "corpus/$t" >/dev/null 2>&1
  echo "== fuzz_$t: $seconds s"
  tests/fuzz/"fuzz_$t" -max_total_time="$seconds" -runs=10000000 -timeout=10 -rss_limit_mb=2048 -max_len=65536 -print_final_stats=1 \
    "corpus/$t" 2>&1 | tee "fuzz_$t.log" | grep -E "^(#[0-9]+ +DONE|stat::number_of_executed_units|stat::peak_rss|==[0-9]+==ERROR|SUMMARY)" || true
  if grep -qE "==[0-9]+== ?ERROR|deadly signal|[Tt]imeout after|out-of-memory|SUMMARY: libFuzzer" "fuzz_$t.log"; then
    echo "FINDING in fuzz_$t: see build-fuzz/fuzz_$t.log"; exit 1
  fi
done
