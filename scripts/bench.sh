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
"$b/bench/glint_raytrace_bench" --benchmark_filter='trace/helmet/' \
    --benchmark_format=json > "$out/raw.json"
# glint's own throughput with the code glint itself runs on this CPU.
render_bench="$b/bench/glint_render_bench"
case "$("$b/glint" --version)" in
    *"x86-64-v3 code"*) [ -x "${render_bench}_x86_64_v3" ] && render_bench="${render_bench}_x86_64_v3" ;;
esac
echo "glint's throughput from $(basename "$render_bench")"
"$render_bench" --benchmark_format=json > "$out/render.json"
if [ -x "$b/bench/glint_pose_bench" ]; then "$b/bench/glint_pose_bench"; fi
python3 - "$out/raw.json" "$out/render.json" <<'PY'
import json, sys
# Benchmarks registered with UseRealTime() carry a "/real_time" suffix.
def load(path):
    return {b["name"].replace("/real_time", ""): b for b in json.load(open(path))["benchmarks"]}
raw = load(sys.argv[1])
ren = load(sys.argv[2])
ri = raw["trace/helmet/raw_rtcIntersect1"]["rays/s"]
ro = raw["trace/helmet/raw_rtcOccluded1"]["rays/s"]
pk = raw["trace/helmet/glint_packet16_camera"]["rays/s"]
pc = raw["trace/helmet/raw_rtcIntersect1_camera"]["rays/s"]
loop = raw["trace/helmet/raw_path_loop_culled"]
ls, lr = loop["segments/s"], loop["rays/s"]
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
    print(f"{name}: {b['render_s']:.2f} s render, {b['samples/s']/1e6:.2f} M samples/s")
    print(f"  {seg/1e6:.2f} M traced path segments/s: ratio {seg/ri:.2f} to raw "
          f"rtcIntersect1, {seg/ls:.2f} to the path loop's segments/s")
    print(f"  {rays/1e6:.2f} M traced rays/s incl. shadow rays: ratio {rays/lr:.2f} to the "
          f"path loop's rays/s")
    print(f"  counting the culled camera rays as resolved segments: "
          f"{(seg + culled)/1e6:.2f} M/s, ratio {(seg + culled)/ri:.2f} to rtcIntersect1")
PY
if [ -x "$b/bench/glint_scaling_bench" ]; then
    # Medians of GLINT_SCALING_REPS runs per row (default 3); about a minute on 2 cores.
    "$b/bench/glint_scaling_bench" --reps "${GLINT_SCALING_REPS:-3}"
fi
