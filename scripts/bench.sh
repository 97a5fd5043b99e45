#!/usr/bin/env bash
# Runs glint's benchmarks on an otherwise idle machine and prints the figures the
# issues ask for: raw Embree throughput on DamagedHelmet's scene, glint's own path
# segments per second on the same scene, and their ratio, plus posing speed, then the
# scaling tables (build and render time vs triangles, resolution and spp).
# Usage: scripts/bench.sh [build-dir]   (build with scripts/build.sh first)
set -euo pipefail
cd "$(dirname "$0")/.."
b=${1:-build}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
# glint's own throughput with the code glint itself runs on this CPU.
render_bench="$b/bench/glint_render_bench"
case "$("$b/glint" --version)" in
    *"x86-64-v3 code"*) [ -x "${render_bench}_x86_64_v3" ] && render_bench="${render_bench}_x86_64_v3" ;;
esac
echo "glint's throughput from $(basename "$render_bench")"
# This kind of virtual machine drifts by 10-30% within minutes, so raw Embree and glint
# are measured in alternation, GLINT_BENCH_ROUNDS times (default 3): each ratio divides
# figures taken a minute apart at most, and the median ratio is reported.
rounds=${GLINT_BENCH_ROUNDS:-3}
for r in $(seq "$rounds"); do
    "$b/bench/glint_raytrace_bench" --benchmark_filter='trace/helmet/' \
        --benchmark_format=json > "$out/raw$r.json"
    "$render_bench" --benchmark_format=json > "$out/render$r.json"
done
if [ -x "$b/bench/glint_pose_bench" ]; then "$b/bench/glint_pose_bench"; fi
python3 - "$out" "$rounds" <<'PY'
import json, statistics, sys
# Benchmarks registered with UseRealTime() carry a "/real_time" suffix.
def load(path):
    return {b["name"].replace("/real_time", ""): b for b in json.load(open(path))["benchmarks"]}
out, rounds = sys.argv[1], int(sys.argv[2])
ratios = {}
for r in range(1, rounds + 1):
    raw = load(f"{out}/raw{r}.json")
    ren = load(f"{out}/render{r}.json")
    ri = raw["trace/helmet/raw_rtcIntersect1"]["rays/s"]
    ro = raw["trace/helmet/raw_rtcOccluded1"]["rays/s"]
    pk = raw["trace/helmet/glint_packet16_camera"]["rays/s"]
    pc = raw["trace/helmet/raw_rtcIntersect1_camera"]["rays/s"]
    loop = raw["trace/helmet/raw_path_loop_culled"]
    ls, lr = loop["segments/s"], loop["rays/s"]
    print(f"round {r}:")
    print(f"raw Embree, DamagedHelmet, 2 threads: rtcIntersect1 {ri/1e6:.2f} M/s, "
          f"rtcOccluded1 {ro/1e6:.2f} M/s, primary rays one by one {pc/1e6:.2f} M/s, "
          f"in 16-wide packets {pk/1e6:.2f} M/s")
    print(f"raw shading-free path loop (<= 4 bounces, 1 shadow ray per hit, camera rays "
          f"culled as glint culls them): {ls/1e6:.2f} M path segments/s, {lr/1e6:.2f} M "
          f"rays/s incl. shadow rays")
    for name, b in ren.items():
        seg = b["segments/s"]
        culled = b.get("culled/s", 0.0)
        rays = b["rays/s"]
        ratios.setdefault(name, []).append((seg / ri, seg / ls))
        print(f"{name}: {b['render_s']:.2f} s render, {b['samples/s']/1e6:.2f} M samples/s")
        print(f"  {seg/1e6:.2f} M traced path segments/s: ratio {seg/ri:.2f} to raw "
              f"rtcIntersect1, {seg/ls:.2f} to the path loop's segments/s")
        print(f"  {rays/1e6:.2f} M traced rays/s incl. shadow rays: ratio {rays/lr:.2f} to the "
              f"path loop's rays/s")
        print(f"  counting the culled camera rays as resolved segments: "
              f"{(seg + culled)/1e6:.2f} M/s, ratio {(seg + culled)/ri:.2f} to rtcIntersect1")
print(f"medians over {rounds} rounds (each ratio within one round):")
for name, pairs in ratios.items():
    print(f"  {name}: segments/s {statistics.median(p[0] for p in pairs):.2f} of raw "
          f"rtcIntersect1, {statistics.median(p[1] for p in pairs):.2f} of the path loop's")
PY
if [ -x "$b/bench/glint_scaling_bench" ]; then
    # Medians of GLINT_SCALING_REPS runs per row (default 3); about a minute on 2 cores.
    "$b/bench/glint_scaling_bench" --reps "${GLINT_SCALING_REPS:-3}"
fi
