#!/usr/bin/env bash
# glint against Blender Cycles (issue #4): renders assets that glint's golden tests do not
# use with both renderers at one explicit camera, uniform white environment and high spp,
# then prints means, RMSE, coverage and glint diff's FLIP per asset, with side-by-side PNGs.
# Usage: scripts/cycles/compare.sh OUTDIR [--size 256] [--spp 1024] [--reuse] [--sky] [ASSET...]
# (--sky: a directional test sky instead of the uniform white one, for normal maps)
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
repo="$(cd "$here/../.." && pwd)"
GLINT="${GLINT:-$repo/build/glint}"
ASSETS="${GLINT_SHARED_ASSETS:-$repo/../shared/assets}"
BLENDER="${BLENDER:-blender}"
PY=/usr/bin/python3  # Debian's python3-numpy and python3-openimageio live here

# Assets absent from glint's goldens (reference_images/), with the file form to load.
default_assets=(
  DamagedHelmet/glTF-Binary/DamagedHelmet.glb
  WaterBottle/glTF/WaterBottle.gltf
  BoxTextured/glTF-Binary/BoxTextured.glb
  Duck/glTF-Binary/Duck.glb
  OrientationTest/glTF-Binary/OrientationTest.glb
  MultiUVTest/glTF-Binary/MultiUVTest.glb
  NormalTangentTest/glTF/NormalTangentTest.gltf
  TextureCoordinateTest/glTF-Binary/TextureCoordinateTest.glb
  TextureTransformTest/glTF/TextureTransformTest.gltf
)

usage() { sed -n 2,6p "$0" | sed 's/^# \{0,1\}//'; exit 3; }
[[ $# -ge 1 ]] || usage
out="$1"; shift
size=256; spp=1024; reuse=0; sky=0; assets=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    --size) size="$2"; shift 2 ;;
    --spp) spp="$2"; shift 2 ;;
    --reuse) reuse=1; shift ;;
    --sky) sky=1; shift ;;
    -h|--help) usage ;;
    *) assets+=("$1"); shift ;;
  esac
done
[[ ${#assets[@]} -gt 0 ]] || assets=("${default_assets[@]}")

for tool in "$GLINT" "$BLENDER" "$PY"; do
  command -v "$tool" >/dev/null || { echo "compare.sh: $tool not found" >&2; exit 2; }
done
case "$(cd "$(dirname "$out")" 2>/dev/null && pwd)/" in
  "$repo"/*) echo "compare.sh: write outside the repository, not into $out" >&2; exit 3 ;;
esac
mkdir -p "$out"
log="$out/timings.log"
: > "$log"

fov=40
seed=1
glint_env=(--env-color 1,1,1)
cycles_env=(--env-color 1,1,1)
if [[ $sky -eq 1 ]]; then
  "$PY" "$here/image_metrics.py" make-env "$out/sky.exr"
  glint_env=(--env "$out/sky.exr")
  cycles_env=(--env-map "$out/sky.exr")
fi
for rel in "${assets[@]}"; do
  file="$ASSETS/$rel"
  name="$(basename "${rel%.*}")"
  [[ -f "$file" ]] || { echo "compare.sh: missing $file" >&2; exit 2; }
  d="$out/$name"; mkdir -p "$d"
  "$GLINT" inspect --json "$file" > "$d/inspect.json"
  read -r cam_pos cam_target < <("$PY" "$here/image_metrics.py" camera "$d/inspect.json" --fov "$fov")
  echo "$name camera position $cam_pos target $cam_target" >> "$log"

  if [[ $reuse -eq 0 || ! -f "$d/glint.exr" ]]; then
    echo "$name glint: $(uptime)" >> "$log"
    start=$(date +%s.%N)
    "$GLINT" render "$file" -o "$d/glint.exr" --width "$size" --height "$size" --spp "$spp" \
      --seed "$seed" --max-bounces 8 --threads 2 "${glint_env[@]}" \
      --camera-position "$cam_pos" --camera-target "$cam_target" --fov "$fov" \
      > "$d/glint.log" 2>&1 || { echo "compare.sh: glint failed on $name (see $d/glint.log)" >&2; exit 2; }
    echo "$name glint wall $(echo "$(date +%s.%N) - $start" | bc) s" >> "$log"
  fi
  if [[ $reuse -eq 0 || ! -f "$d/cycles.exr" ]]; then
    echo "$name cycles: $(uptime)" >> "$log"
    start=$(date +%s.%N)
    "$BLENDER" -b -noaudio --factory-startup --debug-cycles -P "$here/render_cycles.py" -- \
      --gltf "$file" --out "$d/cycles.exr" --width "$size" --height "$size" --spp "$spp" \
      --seed "$seed" --max-bounces 8 --threads 2 "${cycles_env[@]}" \
      --camera-position "$cam_pos" --camera-target "$cam_target" --fov "$fov" \
      > "$d/cycles.log" 2> "$d/cycles.err" || { echo "compare.sh: Cycles failed on $name (see $d/cycles.err)" >&2; exit 2; }
    [[ -f "$d/cycles.exr" ]] || { echo "compare.sh: Cycles wrote no image for $name" >&2; exit 2; }
    echo "$name cycles wall $(echo "$(date +%s.%N) - $start" | bc) s; $(grep path_tracing_seconds "$d/cycles.log" || true)" >> "$log"
  fi

  "$PY" "$here/image_metrics.py" compare "$d/glint.exr" "$d/cycles.exr" \
    --png "$out/${name}_glint_cycles_diff.png" --json "$d/metrics.json" > /dev/null
  # glint's own image diff (exit 1 = changed beyond its noise model, expected here: the
  # BRDFs differ); its FLIP is the perceptual figure.
  set +e
  "$GLINT" diff "$d/glint.exr" "$d/cycles.exr" --report "$d/diff.json" -o "$d/diff" -q
  set -e
done

"$PY" - "$out" "${assets[@]}" <<'EOF'
import json, os, sys
out = sys.argv[1]
# Tolerances (see README.md): glTF Appendix B vs Blender 3.4's Principled BSDF predict
# Cycles brighter by 3% (roughness 0.3) to 11% (roughness 1) on dielectrics under a
# uniform white sky; 15% leaves room for interreflection. What an affine colour fit
# (Burley scaling + the added specular) leaves must stay within 12% of the mean: the
# fit cannot remove the angular spread of the BRDF gap (9% on BoxTextured, roughness 1),
# while texture, normal-map and orientation bugs leave tens of percent. Coverage must
# agree to 0.5% of the pixels (antialiased edges only).
REL_TOL, STRUCT_TOL, ALPHA_TOL = 0.15, 0.12, 0.005
head = ("asset", "cov_g", "cov_c", "|dA|", "Lg_cov", "Lc_cov", "rel_dL", "RMSE",
        "rel_RMSE", "struct", "noise", "FLIP", "diff", "check")
print(("%-22s" + " %8s" * (len(head) - 1)) % head)
for rel in sys.argv[2:]:
    name = os.path.splitext(os.path.basename(rel))[0]
    m = json.load(open(os.path.join(out, name, "metrics.json")))
    d = json.load(open(os.path.join(out, name, "diff.json")))
    v = d["views"][0]
    ok = (abs(m["covered_rel_diff"]) <= REL_TOL and m["covered_struct_rel_rmse"] <= STRUCT_TOL
          and m["alpha_mean_abs_diff"] <= ALPHA_TOL)
    print(("%-22s" + " %8.4f" * 11 + " %8s %8s") % (
        name, m["coverage_glint"], m["coverage_cycles"], m["alpha_mean_abs_diff"],
        m["covered_mean_lum_glint"], m["covered_mean_lum_cycles"], m["covered_rel_diff"],
        m["rmse_rgb"], m["covered_rel_rmse"], m["covered_struct_rel_rmse"],
        m.get("covered_noise_rel", float("nan")), v["flip_mean"], d["verdict"],
        "ok" if ok else "CHECK"))
print("columns: coverage (mean alpha) glint/Cycles, mean |alpha difference|, mean luminance over")
print("pixels covered in both, (glint - Cycles) / Cycles, RMSE over all pixels (linear RGB),")
print("covered RMSE / Cycles mean, residual of an affine colour fit / mean (structure),")
print("noise floor of that figure (glint's variance AOV, both renderers assumed alike),")
print("glint diff FLIP and verdict; check against the tolerances in README.md.")
EOF
echo "side-by-side PNGs (glint | Cycles | signed luminance difference): $out/*_glint_cycles_diff.png"
echo "timings and load: $log"
