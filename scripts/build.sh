#!/usr/bin/env bash
# Configures and builds glint in ./build (Release, warnings as errors). Extra arguments
# go to CMake's configure step after the defaults, so they override them, e.g.
#   GLINT_BUILD_DIR=build-asan scripts/build.sh -DGLINT_SANITIZE="address;undefined" \
#       -DCMAKE_BUILD_TYPE=RelWithDebInfo   (the last -D of a variable wins)
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${GLINT_BUILD_DIR:-build}
cmake -S . -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DGLINT_WERROR=ON "$@"
cmake --build "$build_dir" -j2
