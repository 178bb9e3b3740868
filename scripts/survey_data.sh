#!/usr/bin/env bash
# Survey of the estimator on real data: runs `curv estimate -q -m METHOD --csv` on every mesh and
# point cloud of a data directory (meshes/*, clouds/*) and, with --psb, on the models of the
# Princeton Segmentation Benchmark (psb/<id>/<id>.off, numeric order), and prints a Markdown table
# with a row per file: vertices, share and counts of the vertices that are not `ok`, the 99th
# percentile p99 of max(|k1|,|k2|) over the ok vertices, the largest value, its ratio to p99, the
# vertices above 50 p99, the worst vertex, NaN/inf fields (there must be none), exit code and wall
# seconds; then a summary line. A failing `curv estimate` is recorded in its row, not fatal.
# Usage: scripts/survey_data.sh [DATA_DIR] [--method M] [--jobs N] [--psb DIR_OR_TARBALL]
#          [--limit N] [--psb-only] [--csv FILE] [--md FILE] [-- ESTIMATE_FLAGS...]
#   DATA_DIR: default $root/../shared/data (absent: skipped with a message, exit 0).
#   --psb: a directory holding psb/<id>/<id>.off (or <id>/<id>.off), or the tarball psb360.tar.xz,
#     unpacked into a temporary directory under ${TMPDIR:-/tmp} and removed at the end.
#   --limit N: the first N psb models only. --psb-only: leave out the meshes and clouds.
#   --jobs N: passed as --threads N. After --: more flags of `curv estimate`, as they are.
# The curv binary is "${CURV:-$build_dir/apps/curv}" (not built here). Statistics: survey_stats.py.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
curv="${CURV:-$build_dir/apps/curv}"
stats="$root/scripts/survey_stats.py"

usage() { sed -n '9,16p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'; }
die() { echo "survey_data.sh: $*" >&2; exit 1; }
need() { [[ $# -ge 2 && -n "$2" ]] || die "$1 needs a value"; }

data="$root/../shared/data"; method=robust; threads=(); psb=""; limit=""; psb_only=0
out_csv=""; out_md=""; extra=()
while [[ $# -gt 0 ]]; do
  case "$1" in
    -m|--method) need "$@"; method="$2"; shift 2 ;;
    -j|--jobs|--threads) need "$@"; threads=(--threads "$2"); shift 2 ;;
    --psb) need "$@"; psb="$2"; shift 2 ;;
    --limit) need "$@"; [[ "$2" =~ ^[0-9]+$ ]] || die "--limit needs a number"; limit="$2"; shift 2 ;;
    --psb-only) psb_only=1; shift ;;
    --csv) need "$@"; out_csv="$2"; shift 2 ;;
    --md) need "$@"; out_md="$2"; shift 2 ;;
    -h|--help) usage; exit 0 ;;
    --) shift; extra=("$@"); break ;;
    -*) die "unknown option $1 (see --help)" ;;
    *) data="$1"; shift ;;
  esac
done
[[ $psb_only == 0 || -n "$psb" ]] || die "--psb-only needs --psb"
[[ -z "$limit" || -n "$psb" ]] || die "--limit needs --psb"
[[ -x "$curv" ]] || { echo "survey_data.sh: no curv binary at $curv (build it, or set CURV)" >&2; exit 2; }

work="$(mktemp -d "${TMPDIR:-/tmp}/curv_survey.XXXXXX")"
trap 'rm -rf "$work"' EXIT
trap 'exit 130' INT TERM

# The inputs, as "label<TAB>path" lines, in the order they are processed.
list="$work/inputs"; : > "$list"
if [[ $psb_only == 0 ]]; then
  if [[ -d "$data/meshes" || -d "$data/clouds" ]]; then
    data="$(cd "$data" && pwd)"
    for sub in meshes clouds; do
      [[ -d "$data/$sub" ]] || continue
      find -L "$data/$sub" -maxdepth 1 -type f -printf "$sub/%f\t%p\n" | LC_ALL=C sort >> "$list"
    done
  else
    echo "survey_data.sh: no data in $data (meshes/, clouds/): skipped" >&2
    [[ -n "$psb" ]] || exit 0
  fi
fi
if [[ -n "$psb" ]]; then
  if [[ -f "$psb" ]]; then
    echo "survey_data.sh: unpacking $psb into $work/unpacked" >&2
    mkdir "$work/unpacked"
    tar -xf "$psb" -C "$work/unpacked" --wildcards 'psb/*/*.off'
    psb="$work/unpacked/psb"
  elif [[ -d "$psb/psb" ]]; then
    psb="$psb/psb"
  fi
  [[ -d "$psb" ]] || { echo "survey_data.sh: no psb directory or tarball at $psb" >&2; exit 2; }
  n=0
  while read -r id; do
    [[ -n "$limit" && $n -ge $limit ]] && break
    [[ -f "$psb/$id/$id.off" ]] || continue
    printf 'psb/%s/%s.off\t%s\n' "$id" "$id" "$psb/$id/$id.off" >> "$list"
    n=$((n + 1))
  done < <(find "$psb" -mindepth 1 -maxdepth 1 -type d -printf '%f\n' | grep -E '^[0-9]+$' | sort -n)
  [[ $n -gt 0 ]] || echo "survey_data.sh: no psb/<id>/<id>.off under $psb" >&2
fi
total=$(wc -l < "$list")
[[ $total -gt 0 ]] || { echo "survey_data.sh: nothing to survey" >&2; exit 0; }

rows="$work/rows.jsonl"; : > "$rows"
i=0
while IFS=$'\t' read -r label path; do
  i=$((i + 1))
  rm -f "$work/est.csv"
  start=$EPOCHREALTIME
  rc=0
  "$curv" estimate -q -m "$method" "${threads[@]}" --csv "$work/est.csv" "${extra[@]}" "$path" \
    2> "$work/stderr" < /dev/null || rc=$?
  secs=$(awk -v a="$start" -v b="$EPOCHREALTIME" 'BEGIN {printf "%.3f", b - a}')
  python3 "$stats" row --file "$label" --csv "$work/est.csv" --rc "$rc" --seconds "$secs" \
    --stderr "$work/stderr" >> "$rows"
  printf '[%d/%d] %s: exit %d, %.1f s\n' "$i" "$total" "$label" "$rc" "$secs" >&2
done < "$list"
rm -f "$work/est.csv"

report=(report "$rows" --title "curv estimate -m $method${extra[*]:+ ${extra[*]}}")
[[ -n "$out_md" ]] && report+=(--md "$out_md")
[[ -n "$out_csv" ]] && report+=(--csv "$out_csv")
python3 "$stats" "${report[@]}"
