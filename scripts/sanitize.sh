#!/usr/bin/env bash
# Builds glint with AddressSanitizer + UndefinedBehaviorSanitizer in build-asan and runs
# the whole test suite there. RelWithDebInfo keeps -O2 (renders stay fast enough) with
# line numbers in reports. GLINT_SANITIZED=1 is compiled in. Embree, TBB and
# OpenImageIO are not instrumented; ASan still checks every access glint makes and
# intercepts their malloc/free.
set -euo pipefail
cd "$(dirname "$0")/.."
GLINT_BUILD_DIR=build-asan bash scripts/build.sh -DGLINT_SANITIZE="address;undefined" \
    -DCMAKE_BUILD_TYPE=RelWithDebInfo -DGLINT_BUILD_BENCH=OFF
ASAN_OPTIONS=${ASAN_OPTIONS:-abort_on_error=0:detect_stack_use_after_return=0} \
UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1} \
    ctest --test-dir build-asan --output-on-failure -j2 --timeout 1800
