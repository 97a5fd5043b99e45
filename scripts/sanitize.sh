#!/usr/bin/env bash
# The sanitizer pass (issue 6): ONE clang build in ./build-asan with AddressSanitizer +
# UndefinedBehaviorSanitizer (UB fatal: -fno-sanitize-recover) plus libFuzzer's coverage
# instrumentation (fuzzer-no-link). It serves both the whole test suite, run here a second
# time, and the libFuzzer target (scripts/fuzz.sh links tests/fuzz against this same
# library), so CI builds the library twice in all, not three times. -O1 -g: ASan's advice
# (fast enough, exact stacks), NDEBUG as in release. Embree, TBB and OpenImageIO are not
# instrumented; ASan still checks every access glint makes and intercepts their malloc/free.
# Usage: scripts/sanitize.sh [--build-only]    (GLINT_ASAN_BUILD_DIR, default build-asan)
set -euo pipefail
cd "$(dirname "$0")/.."
b=${GLINT_ASAN_BUILD_DIR:-build-asan}
cmake -S . -B "$b" -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_BUILD_TYPE=RelWithDebInfo \
      "-DCMAKE_CXX_FLAGS_RELWITHDEBINFO=-O1 -g -DNDEBUG" -DGLINT_WERROR=ON \
      -DGLINT_SANITIZE="address;undefined" -DGLINT_BUILD_FUZZ=ON -DGLINT_BUILD_TESTS=ON \
      -DGLINT_BUILD_BENCH=OFF
cmake --build "$b" -j2
[ "${1:-}" = --build-only ] && exit 0

# Leaks are checked (ASan's default on Linux); UB stops the process with a stack.
# --timeout 900: no single test comes near it (the slowest sanitized test takes well under
# a minute); it only bounds a hang.
ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:detect_stack_use_after_return=0} \
UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1} \
    ctest --test-dir "$b" --output-on-failure -j2 --timeout 900
