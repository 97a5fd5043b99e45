#!/usr/bin/env bash
# Installs glint's build and test dependencies from Debian 12 packages.
# Idempotent: packages already present are left as they are. Needs root (or sudo).
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libembree-dev libopenimageio-dev openimageio-tools libopenexr-dev
  libpng-dev libjpeg62-turbo-dev libwebp-dev
  libtinygltf-dev libstb-dev libglm-dev libtbb-dev
  libcli11-dev libfmt-dev nlohmann-json3-dev
  libdraco-dev libmeshoptimizer-dev
  libgtest-dev libbenchmark-dev
  clang libclang-rt-14-dev
  strace
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#packages[@]} packages already installed"
  exit 0
fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
echo "install_deps: installing ${missing[*]}"
"${sudo_cmd[@]}" apt-get update
"${sudo_cmd[@]}" apt-get install -y --no-install-recommends "${missing[@]}"
