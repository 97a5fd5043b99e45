#!/usr/bin/env bash
# Runs the libFuzzer importer target (tests/fuzz/import_fuzz.cpp: import, image decoding,
# posing) for a bounded time, seeded with ../shared/assets (.gltf/.glb up to 4 MiB) and
# the hostile corpus tests/data/hostile. The target is built by scripts/sanitize.sh in
# the same clang ASan + UBSan build (build-asan) as the sanitized test suite, against the
# same library. New inputs go to build-asan/fuzz/corpus, crashes to
# build-asan/fuzz/artifacts/; the script exits nonzero on a crash, leak, UB, timeout
# (-timeout) or out-of-memory (-rss_limit_mb). Turn each artifact into a hostile case
# (tests/data/hostile/generate.py + cases.json).
# Usage: scripts/fuzz.sh [seconds]   (default 120, as CI runs it)
# The longer run, before a release or after importer changes: scripts/fuzz.sh 3600 (it
# keeps build-asan/fuzz/corpus, so repeated runs go on from where the last one stopped;
# add -jobs by running two at once only on an otherwise idle machine).
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-120}
b=${GLINT_ASAN_BUILD_DIR:-build-asan}
# Configure + build (incremental: nothing to do when sanitize.sh has just built it).
bash scripts/sanitize.sh --build-only >/dev/null
fz="$b/fuzz"
seeds="$fz/seeds"
rm -rf "$seeds"
mkdir -p "$seeds" "$fz/corpus" "$fz/artifacts"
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
"$b/tests/fuzz/glint_import_fuzz" "$fz/corpus" "$seeds" \
    -max_total_time="$seconds" -max_len=262144 -timeout=10 -rss_limit_mb=2048 \
    -artifact_prefix="$fz/artifacts/" -print_final_stats=1
