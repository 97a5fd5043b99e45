#!/usr/bin/env bash
# Builds the libFuzzer importer target (tests/fuzz/import_fuzz.cpp) with clang++ in
# ./build-fuzz and runs it for a bounded time, seeded with ../shared/assets (.gltf/.glb
# up to 4 MiB) and the hostile corpus tests/data/hostile. New inputs go to
# build-fuzz/corpus, crashes to build-fuzz/artifacts/ (turn each into a hostile case).
# Usage: scripts/fuzz.sh [seconds]   (default 120; a longer run: scripts/fuzz.sh 3600)
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-120}
b=${GLINT_FUZZ_BUILD_DIR:-build-fuzz}
cmake -S . -B "$b" -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      -DGLINT_BUILD_FUZZ=ON -DGLINT_BUILD_TESTS=OFF -DGLINT_BUILD_BENCH=OFF
cmake --build "$b" --target glint_import_fuzz -j2

seeds="$b/seeds"
rm -rf "$seeds"
mkdir -p "$seeds" "$b/corpus" "$b/artifacts"
n=0
add_seed() {
  cp "$1" "$seeds/seed_$n.${1##*.}"
  n=$((n + 1))
}
if [ -d ../shared/assets ]; then
  while IFS= read -r -d '' f; do add_seed "$f"; done \
    < <(find ../shared/assets \( -name '*.gltf' -o -name '*.glb' \) -size -4M -print0 | sort -z)
fi
while IFS= read -r -d '' f; do add_seed "$f"; done \
  < <(find tests/data/hostile -type f \( -name '*.gltf' -o -name '*.glb' \) -size -4M -print0 |
      sort -z)
echo "fuzz: $n seeds, running ${seconds} s"
# -rss_limit_mb: the importer's limits (see fuzz_options) keep a sane input far below it;
# -timeout: one input taking 10 s is a hang worth reporting.
ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1} \
"$b/tests/fuzz/glint_import_fuzz" "$b/corpus" "$seeds" \
    -max_total_time="$seconds" -max_len=262144 -timeout=10 -rss_limit_mb=2048 \
    -artifact_prefix="$b/artifacts/" -print_final_stats=1
