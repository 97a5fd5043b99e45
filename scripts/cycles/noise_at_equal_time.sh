#!/usr/bin/env bash
# Noise at equal time (issue #7): DamagedHelmet at 512x512 on 2 threads under a uniform
# white sky. Cycles renders 64 spp (its path-tracing time T); glint renders with
# --time-budget T and with --spp 64; each image's RMSE is taken against its OWN renderer's
# converged reference (the BRDFs differ). Usage:
#   scripts/cycles/noise_at_equal_time.sh OUTDIR [--ref-spp 2048] [--rounds 2] [--reuse-refs]
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
GLINT="${GLINT:-$repo/build/glint}"
ASSETS="${GLINT_SHARED_ASSETS:-$repo/../shared/assets}"
BLENDER="${BLENDER:-blender}"
PY=/usr/bin/python3

[[ $# -ge 1 ]] || { sed -n 2,6p "$0" | sed 's/^# \{0,1\}//'; exit 3; }
out="$1"; shift
ref_spp=2048; rounds=2; reuse_refs=0; size=512; spp=64
while [[ $# -gt 0 ]]; do
  case "$1" in
    --ref-spp) ref_spp="$2"; shift 2 ;;
    --rounds) rounds="$2"; shift 2 ;;
    --reuse-refs) reuse_refs=1; shift ;;
    --size) size="$2"; shift 2 ;;
    *) echo "noise_at_equal_time.sh: unknown option $1" >&2; exit 3 ;;
  esac
done
case "$(cd "$(dirname "$out")" 2>/dev/null && pwd)/" in
  "$repo"/*) echo "noise_at_equal_time.sh: write outside the repository" >&2; exit 3 ;;
esac
mkdir -p "$out"
file="$ASSETS/DamagedHelmet/glTF-Binary/DamagedHelmet.glb"
[[ -f "$file" ]] || { echo "noise_at_equal_time.sh: missing $file" >&2; exit 2; }

"$GLINT" inspect --json "$file" > "$out/inspect.json"
# glint's auto framing direction (azimuth 35, elevation 20, 40 degree lens), with the
# bounding sphere fitting the frame, as a fixed explicit camera both renderers share.
read -r pos target < <("$PY" "$here/image_metrics.py" camera "$out/inspect.json" --margin 1.0)
common=(--width "$size" --height "$size" --max-bounces 8 --threads 2
        --camera-position "$pos" --camera-target "$target" --fov 40 --env-color 1,1,1)
log="$out/log.txt"
echo "camera position $pos target $target; $(date -u)" | tee "$log"

now() { date +%s.%N; }
elapsed() { echo "$(now) - $1" | bc; }

cycles() {  # cycles OUT SPP SEED -> prints "path_tracing_seconds wall_seconds"
  local s; s=$(now)
  "$BLENDER" -b -noaudio --factory-startup --debug-cycles -P "$here/render_cycles.py" -- \
    --gltf "$file" --out "$1" --spp "$2" --seed "$3" "${common[@]}" \
    > "$1.log" 2> "$1.err" || { echo "Cycles failed, see $1.err" >&2; exit 2; }
  local w; w=$(elapsed "$s")
  local pt; pt=$(sed -n 's/^render_cycles: path_tracing_seconds=//p' "$1.log")
  [[ -n "$pt" ]] || { echo "no Cycles path tracing time in $1.log" >&2; exit 2; }
  echo "$pt $w"
}

glint() {  # glint OUT SEED ARGS... -> prints "render_seconds wall_seconds spp"
  local o="$1" seed="$2"; shift 2
  local s; s=$(now)
  "$GLINT" render "$file" -o "$o" --seed "$seed" --stats "${common[@]}" "$@" \
    > "$o.log" 2>&1 || { echo "glint failed, see $o.log" >&2; exit 2; }
  local w; w=$(elapsed "$s")
  local r; r=$(sed -n 's/^phases:.*, render \([0-9.]*\) s.*/\1/p' "$o.log")
  local n; n=$(sed -n 's/^spp: \([0-9]*\) of.*/\1/p' "$o.log")
  echo "$r $w $n"
}

# References first: independent seeds (7) from the test images (1, 2, ...), so the
# reference noise is independent of the image's; it adds ref_noise^2 = rmse^2 * 64 /
# ref_spp to each squared RMSE, the same fraction for both renderers.
if [[ $reuse_refs -eq 0 || ! -f "$out/cycles_ref.exr" ]]; then
  echo "Cycles reference ${ref_spp} spp: $(uptime)" | tee -a "$log"
  echo "  -> $(cycles "$out/cycles_ref.exr" "$ref_spp" 7) (path tracing s, wall s)" | tee -a "$log"
fi
if [[ $reuse_refs -eq 0 || ! -f "$out/glint_ref.exr" ]]; then
  echo "glint reference ${ref_spp} spp: $(uptime)" | tee -a "$log"
  echo "  -> $(glint "$out/glint_ref.exr" 7 --spp "$ref_spp") (render s, wall s, spp)" | tee -a "$log"
fi

results="$out/results.txt"; : > "$results"
for ((r = 1; r <= rounds; ++r)); do
  echo "round $r: $(uptime)" | tee -a "$log"
  read -r T cw < <(cycles "$out/cycles_${spp}_r$r.exr" "$spp" "$r")
  echo "  Cycles ${spp} spp: path tracing $T s, process wall $cw s; $(uptime)" | tee -a "$log"
  read -r gbr gbw gbn < <(glint "$out/glint_budget_r$r.exr" "$r" --spp 100000 --time-budget "$T")
  echo "  glint --time-budget $T: render $gbr s, wall $gbw s, $gbn spp; $(uptime)" | tee -a "$log"
  read -r g64r g64w g64n < <(glint "$out/glint_${spp}_r$r.exr" "$r" --spp "$spp")
  echo "  glint ${spp} spp: render $g64r s, wall $g64w s; $(uptime)" | tee -a "$log"
  ec=$("$PY" "$here/image_metrics.py" rmse "$out/cycles_${spp}_r$r.exr" "$out/cycles_ref.exr")
  eb=$("$PY" "$here/image_metrics.py" rmse "$out/glint_budget_r$r.exr" "$out/glint_ref.exr")
  e64=$("$PY" "$here/image_metrics.py" rmse "$out/glint_${spp}_r$r.exr" "$out/glint_ref.exr")
  echo "$r $T $cw $ec $gbr $gbw $gbn $eb $g64r $g64w $e64" >> "$results"
done

"$PY" - "$results" "$spp" "$ref_spp" <<'EOF'
import sys
rows = [l.split() for l in open(sys.argv[1]) if l.strip()]
spp, ref = sys.argv[2], sys.argv[3]
print()
print("DamagedHelmet 512x512, 2 threads, uniform white; RMSE over all pixels, linear RGB,")
print("each against its own renderer's %s spp reference" % ref)
print("%5s | %10s %9s %10s | %9s %8s %6s %10s | %9s %8s %10s | %8s %8s" % (
    "round", "Cycles T", "wall", "RMSE", "glint(T)", "wall", "spp", "RMSE",
    "glint%s" % spp, "wall", "RMSE", "ratio T", "ratio%s" % spp))
for r in rows:
    (rnd, T, cw, ec, gbr, gbw, gbn, eb, g64r, g64w, e64) = r
    ec, eb, e64 = float(ec), float(eb), float(e64)
    print("%5s | %9.2fs %8.2fs %10.5f | %8.2fs %7.2fs %6s %10.5f | %8.2fs %7.2fs %10.5f | %8.3f %8.3f" % (
        rnd, float(T), float(cw), ec, float(gbr), float(gbw), gbn, eb, float(g64r),
        float(g64w), e64, eb / ec, e64 / ec))
print("ratio T = RMSE(glint at Cycles' path-tracing time) / RMSE(Cycles 64 spp); below 1")
print("means glint is less noisy at equal time (issue #7). ratio%s: glint %s spp / Cycles %s spp." % (spp, spp, spp))
EOF
echo "log with uptime per run: $log"
