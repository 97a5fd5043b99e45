#!/usr/bin/env bash
# Measures the end-to-end figures of issue 7 with the glint executable, each as process
# wall time from exec to the image written (GNU time), plus the --stats phase lines:
#   - DamagedHelmet 512x512, 64 spp, 2 threads, uniform white environment, and the same
#     with an HDR environment (venice_sunset_1k.hdr: its importance map is part of the
#     "lights" phase);
#   - a 256x256 thumbnail of DamagedHelmet with thumb's defaults;
#   - MetalRoughSpheresNoTextures (1.04M triangles): time to the first rendered tile;
#   - peak resident memory against the decoded textures + render geometry.
# Run it on an otherwise idle machine after scripts/build.sh; each command runs
# `repeats` times (default 3) and the fastest run is reported, since a shared machine
# only ever adds time.
# Usage: scripts/perf_targets.sh [build-dir] [repeats]
set -euo pipefail
cd "$(dirname "$0")/.."
b=${1:-build}
repeats=${2:-3}
assets=../shared/assets
helmet=$assets/DamagedHelmet/glTF-Binary/DamagedHelmet.glb
spheres=$assets/MetalRoughSpheresNoTextures/glTF/MetalRoughSpheresNoTextures.gltf
hdr=$assets/environments/venice_sunset_1k.hdr
for f in "$helmet" "$spheres" "$hdr"; do
    [ -e "$f" ] || { echo "missing $f (../shared/assets must be beside the repo)"; exit 1; }
done
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

# best_of NAME CMD...: runs CMD `repeats` times, keeps the stats of the fastest run.
best_of() {
    local name=$1; shift
    local best=""
    for _ in $(seq "$repeats"); do
        rm -f "$out"/*.png  # thumb skips up-to-date outputs
        /usr/bin/time -f "%e %M" -o "$out/time" "$@" > "$out/stdout" 2> "$out/stderr"
        read -r wall rss < "$out/time"
        if [ -z "$best" ] || awk "BEGIN{exit !($wall < $best)}"; then
            best=$wall
            cp "$out/stdout" "$out/best_stdout"
            best_rss=$rss
        fi
    done
    printf '%-44s %6.2f s wall, peak RSS %6.1f MiB\n' "$name" "$best" \
        "$(awk "BEGIN{print $best_rss/1024}")"
    grep -E "^(phases|first tile|peak memory|triangles)" "$out/best_stdout" | sed 's/^/    /' || true
}

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)," \
     "load average $(cut -d' ' -f1-3 /proc/loadavg)"
best_of "render DamagedHelmet 512^2 64spp, white" \
    "$b/glint" render "$helmet" -o "$out/helmet.png" --threads 2 --env-color 1,1,1 --stats
best_of "render DamagedHelmet 512^2 64spp, HDR env" \
    "$b/glint" render "$helmet" -o "$out/helmet_hdr.png" --threads 2 --env "$hdr" --stats
best_of "thumb DamagedHelmet 256^2 (defaults)" \
    "$b/glint" thumb "$helmet" -o "$out/thumb.png" --size 256
best_of "render spheres 1.04M tris 512^2 64spp" \
    "$b/glint" render "$spheres" -o "$out/spheres.png" --threads 2 --env-color 1,1,1 --stats
