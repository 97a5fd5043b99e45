#!/usr/bin/env bash
# Runs glint inspect, pose, render (16x16, 1 spp) and thumb over every .gltf/.glb below a
# folder of files glint has never seen (e.g. a copy of glTF-Validator's test/ tree, which
# is not committed here), under the sanitized build, each run with a time limit. Reports
# per file and subcommand: exit status, whether the output names the file, any sanitizer
# report, a crash (signal) or a timeout; exits 1 if any run crashed, hung, printed a
# sanitizer report, exited with a status glint does not document, or failed without
# naming the file.
#   Usage: scripts/run_foreign_corpus.sh FOLDER [REPORT.tsv]
#   GLINT_EXE (default build-asan/glint, see scripts/sanitize.sh), GLINT_FOREIGN_TIMEOUT
#   (seconds per run, default 60), GLINT_FOREIGN_JOBS (files run at once, default 2).
set -euo pipefail
cd "$(dirname "$0")/.."
if [ $# -lt 1 ] || [ ! -d "$1" ]; then
  echo "usage: $0 FOLDER [REPORT.tsv]" >&2
  exit 3
fi
folder=$(cd "$1" && pwd)
exe=$(realpath "${GLINT_EXE:-build-asan/glint}")
if [ ! -x "$exe" ]; then
  echo "run_foreign_corpus: no glint at $exe (build it with scripts/sanitize.sh)" >&2
  exit 3
fi
# 60 s: a 16x16 render of a tiny file takes well under 5 s even sanitized on a loaded
# 2-core machine; a run this long is a hang.
limit=${GLINT_FOREIGN_TIMEOUT:-60}
jobs=${GLINT_FOREIGN_JOBS:-2}
work=$(mktemp -d "${TMPDIR:-/tmp}/glint_foreign.XXXXXX")
report=${2:-$work/report.tsv}
export exe limit work
# Leak checks stay on (ASan's default); UBSan reports are fatal at compile time
# (-fno-sanitize-recover) and print a stack.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1}

# One file: four runs, one TSV line each:
# file, subcommand, verdict, exit status, names-file (yes/no/-), sanitizer (yes/no),
# warnings, message.
run_file() {
  local file=$1 id sub out rc verdict names san msg warnings
  id=$(printf '%s' "$file" | md5sum | cut -c1-12)
  for sub in inspect pose render thumb; do
    out="$work/$id.$sub"
    mkdir -p "$out"
    local args=()
    case $sub in
      inspect) args=(inspect "$file") ;;
      pose) args=(pose "$file" --out "$out/posed.obj") ;;
      render) args=(render "$file" -o "$out/image.png" --width 16 --height 16 --spp 1) ;;
      thumb) args=(thumb "$file" -o "$out/thumb.png" --size 16) ;;
    esac
    set +e
    (cd "$out" && timeout -k 5 "$limit" "$exe" "${args[@]}" >"$out/stdout" 2>"$out/stderr")
    rc=$?
    set -e
    san=no
    if grep -qE 'AddressSanitizer|LeakSanitizer|UndefinedBehaviorSanitizer|runtime error:' \
         "$out/stderr" "$out/stdout"; then
      san=yes
    fi
    # glint's documented statuses: 0 ok, 2 bad input, 4 (thumb) some inputs failed.
    if [ "$rc" -eq 124 ] || [ "$rc" -eq 137 ]; then verdict=timeout
    elif [ "$san" = yes ]; then verdict=sanitizer
    elif [ "$rc" -gt 128 ]; then verdict="crash(signal $((rc - 128)))"
    elif [ "$rc" -eq 0 ]; then verdict=ok
    elif [ "$rc" -eq 2 ] || { [ "$sub" = thumb ] && [ "$rc" -eq 4 ]; }; then verdict=error
    else verdict="unexpected-status"
    fi
    names=-
    if [ "$verdict" = error ]; then
      if grep -qF "$(basename "$file")" "$out/stderr"; then names=yes; else names=no; fi
    fi
    # The message: the sanitizer's first line, else the last line (glint prints the
    # failure last), else nothing for a clean run; plus the number of warnings.
    if [ "$san" = yes ]; then
      msg=$(grep -m1 -hE 'AddressSanitizer|LeakSanitizer|runtime error' "$out/stderr" "$out/stdout")
    elif [ "$verdict" != ok ]; then
      msg=$(tail -n1 "$out/stderr")
    else
      msg=
    fi
    msg=$(printf '%s' "$msg" | tr '\t' ' ' | cut -c1-200)
    warnings=$(grep -c 'warning:' "$out/stderr" || true)
    printf '%s\t%s\t%s\t%s\t%s\t%s\t%s\t%s\n' "${file#"$FOLDER_PREFIX"}" "$sub" "$verdict" \
      "$rc" "$names" "$san" "$warnings" "$msg"
  done
}
export -f run_file
export FOLDER_PREFIX="$folder/"

start=$(date +%s)
find "$folder" -type f \( -name '*.gltf' -o -name '*.glb' \) -print0 | sort -z |
  xargs -0 -r -n1 -P "$jobs" bash -c 'run_file "$1"' _ > "$work/lines.tsv"
sort "$work/lines.tsv" > "$report"
elapsed=$(( $(date +%s) - start ))

files=$(cut -f1 "$report" | sort -u | wc -l)
runs=$(wc -l < "$report")
count() { awk -F'\t' -v v="$1" '$3 == v' "$report" | wc -l; }
ok=$(count ok); err=$(count error); to=$(count timeout); san=$(count sanitizer)
crash=$(awk -F'\t' '$3 ~ /^crash/' "$report" | wc -l)
odd=$(count unexpected-status)
unnamed=$(awk -F'\t' '$3 == "error" && $5 == "no"' "$report" | wc -l)
files_err=$(awk -F'\t' '$3 != "ok"' "$report" | cut -f1 | sort -u | wc -l)
warned=$(awk -F'\t' '$3 == "ok" && $7 > 0' "$report" | wc -l)

echo "file	subcommand	verdict	status	names-file	sanitizer	warnings	message"
cat "$report"
echo
echo "foreign corpus: $files files, $runs runs in ${elapsed} s (limit ${limit} s per run)"
echo "  runs ok $ok ($warned of them with warnings), error $err (files with an error in" \
     "some subcommand: $files_err)"
echo "  crashes $crash, sanitizer reports $san, timeouts $to, undocumented statuses $odd," \
     "errors not naming the file $unnamed"
echo "  report: $report; outputs: $work"
if [ "$crash" -ne 0 ] || [ "$san" -ne 0 ] || [ "$to" -ne 0 ] || [ "$odd" -ne 0 ] ||
   [ "$unnamed" -ne 0 ]; then
  exit 1
fi
