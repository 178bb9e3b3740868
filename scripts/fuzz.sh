#!/usr/bin/env bash
# Builds the libFuzzer targets of fuzz/ (the main project configured with clang and
# -DCURV_BUILD_FUZZ=ON: the library's own targets, every translation unit instrumented with
# libFuzzer's coverage, ASan and UBSan) and runs each in turn, one process at a time, for
# SECONDS_PER_TARGET seconds (default 60).
#
#   scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]     e.g. scripts/fuzz.sh 600   (all targets)
#                                                             scripts/fuzz.sh 120 ply_ascii seg
#                                                             scripts/fuzz.sh 20   (CI, .ci/run)
#
# Targets: off obj ply_ascii ply_binary_le ply_binary_be stl_ascii stl_binary xyz curvature_csv
# truth_csv seg options. Each starts from its seed corpus: the matching files of tests/data/valid and
# tests/data/malformed, fuzz/seeds/<target>/ and fuzz/regressions/<target>/, copied into
# <build>/work/<target>/corpus (the corpus grows there from run to run; CURV_FUZZ_FRESH=1 starts
# again from the seeds). Nothing in the repository is modified. Crashes, leaks, timeouts and
# out-of-memory inputs go to <build>/artifacts/<target>/; the log of a run to
# <build>/work/<target>/fuzz.log. Prints one summary line per target; exits 1 if any target found
# something, 2 on a build or usage error.
#
# Environment: CURV_FUZZ_BUILD_DIR (default <repo>/build-fuzz), CURV_JOBS (build jobs; ccache
# keyed as scripts/common.sh keys it, so a rebuild of unchanged sources is cheap),
# CURV_FUZZ_FRESH=1, CURV_FUZZ_MAX_LEN (default 8192), CURV_FUZZ_TIMEOUT (seconds per input,
# default 10). A finding is replayed with `<build>/fuzz_<target> <artifact>`; add it, minimised
# (`<build>/fuzz_<target> -minimize_crash=1 -runs=10000 <artifact>`), to fuzz/regressions/<target>/
# so the tests replay it (tests/io/fuzz_regression_test.cpp; tests/apps/ for the options target).
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"  # root, jobs, CCACHE_BASEDIR
build="${CURV_FUZZ_BUILD_DIR:-$root/build-fuzz}"
max_len="${CURV_FUZZ_MAX_LEN:-8192}"
per_input_timeout="${CURV_FUZZ_TIMEOUT:-10}"

seconds="${1:-60}"
if ! [[ "$seconds" =~ ^[0-9]+$ ]] || ((seconds == 0)); then
  echo "usage: scripts/fuzz.sh [SECONDS_PER_TARGET] [TARGET...]" >&2
  exit 2
fi
shift $(($# > 0 ? 1 : 0))

# Toolchain: clang and its libFuzzer runtime come from scripts/deps.txt like everything else.
"$root/scripts/install-deps.sh"
for tool in clang clang++ cmake ninja; do
  command -v "$tool" >/dev/null || { echo "fuzz.sh: $tool not found (see scripts/deps.txt)" >&2; exit 2; }
done

# The main project with -DCURV_BUILD_FUZZ=ON: the library's own targets, every translation unit
# instrumented. Debug, so assertions stay on (CMakeLists.txt sets -O1 for the fuzz build); no
# tests, benchmark or Python module; only the targets and what they link are built.
start=$SECONDS
mkdir -p "$build"
# A build directory configured from another source tree (the former standalone fuzz/ project) is
# configured afresh.
if [[ -f "$build/CMakeCache.txt" ]] &&
  ! grep -qxF "CMAKE_HOME_DIRECTORY:INTERNAL=$root" "$build/CMakeCache.txt"; then
  rm -rf "$build/CMakeCache.txt" "$build/CMakeFiles"
fi
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Debug -DCMAKE_C_COMPILER=clang \
  -DCMAKE_CXX_COMPILER=clang++ -DCURV_BUILD_FUZZ=ON -DCURV_WERROR=ON -DCURV_BUILD_TESTS=OFF \
  -DCURV_BUILD_BENCH=OFF -DCURV_BUILD_PYTHON=OFF >"$build/configure.log" 2>&1 ||
  { tail -n 40 "$build/configure.log" >&2; exit 2; }
cmake --build "$build" -j "$jobs" --target curv_fuzz_targets >"$build/build.log" 2>&1 ||
  { tail -n 40 "$build/build.log" >&2; exit 2; }
echo "fuzz.sh: targets built in $((SECONDS - start)) s"

mapfile -t all_targets <"$build/fuzz-targets.txt"
targets=("$@")
((${#targets[@]} > 0)) || targets=("${all_targets[@]}")
for t in "${targets[@]}"; do
  [[ -x "$build/fuzz_$t" ]] || { echo "fuzz.sh: unknown target '$t' (have: ${all_targets[*]})" >&2; exit 2; }
done

# Seed files of a target from tests/data (by extension, and for PLY and STL by encoding).
ply_format() { head -c 200 "$1" | tr -d '\r' | sed -n 's/^format \([a-z_]*\).*/\1/p' | head -n 1; }
has_nul() { [[ "$(tr -cd '\000' <"$1" | wc -c)" -gt 0 ]]; }
data_seeds() {
  local t="$1" f
  for f in "$root"/tests/data/valid/* "$root"/tests/data/malformed/*; do
    [[ -f "$f" ]] || continue
    case "$t:${f##*.}" in
      off:off | obj:obj | xyz:xyz | seg:seg) echo "$f" ;;
      ply_ascii:ply) [[ "$(ply_format "$f")" == binary_* ]] || echo "$f" ;;
      ply_binary_le:ply) [[ "$(ply_format "$f")" != ascii && "$(ply_format "$f")" != binary_big_endian ]] && echo "$f" ;;
      ply_binary_be:ply) [[ "$(ply_format "$f")" != ascii && "$(ply_format "$f")" != binary_little_endian ]] && echo "$f" ;;
      stl_ascii:stl) has_nul "$f" || echo "$f" ;;
      stl_binary:stl) has_nul "$f" && echo "$f" ;;
    esac
  done
  return 0
}
dict_for() {
  case "$1" in
    ply_*) echo ply ;; stl_*) echo stl ;; *_csv) echo csv ;; *) echo "$1" ;;
  esac
}

export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"

status=0
summary=()
for t in "${targets[@]}"; do
  work="$build/work/$t"
  corpus="$work/corpus"
  artifacts="$build/artifacts/$t"
  [[ "${CURV_FUZZ_FRESH:-0}" == 1 ]] && rm -rf "$corpus"
  mkdir -p "$corpus" "$artifacts"
  n_seeds=0
  while IFS= read -r f; do
    [[ -n "$f" ]] || continue
    cp -f "$f" "$corpus/seed-$(basename "$(dirname "$f")")-$(basename "$f")"
    n_seeds=$((n_seeds + 1))
  done < <(data_seeds "$t"; find "$root/fuzz/seeds/$t" "$root/fuzz/regressions/$t" -type f ! -name '.*' 2>/dev/null)
  corpus_before="$(find "$corpus" -type f | wc -l)"
  marker="$work/started"
  touch "$marker"
  dict="$root/fuzz/dicts/$(dict_for "$t").dict"
  echo "fuzz.sh: $t for ${seconds}s ($corpus_before inputs, $n_seeds of them seeds)"
  rc=0
  "$build/fuzz_$t" "$corpus" -max_total_time="$seconds" -timeout="$per_input_timeout" \
    -max_len="$max_len" -rss_limit_mb=2048 -dict="$dict" -artifact_prefix="$artifacts/" \
    -print_final_stats=1 >"$work/fuzz.log" 2>&1 || rc=$?
  execs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/fuzz.log" | tail -n 1)"
  cov_start="$(grep -m 1 -o 'INITED cov: [0-9]*' "$work/fuzz.log" | grep -o '[0-9]*$' || true)"
  cov_end="$(grep -o 'cov: [0-9]*' "$work/fuzz.log" | tail -n 1 | grep -o '[0-9]*$' || true)"
  corpus_after="$(find "$corpus" -type f | wc -l)"
  found="$(find "$artifacts" -type f -newer "$marker" \( -name 'crash-*' -o -name 'leak-*' -o -name 'timeout-*' -o -name 'oom-*' \) | wc -l)"
  slow="$(find "$artifacts" -type f -newer "$marker" -name 'slow-unit-*' | wc -l)"
  line="$(printf '%-14s execs %10s  corpus %5s -> %-5s  cov %5s -> %-5s  crashes %s  slow %s' "$t" \
    "${execs:-?}" "$corpus_before" "$corpus_after" "${cov_start:-?}" "${cov_end:-?}" "$found" "$slow")"
  if ((rc != 0 || found > 0)); then
    status=1
    line+="  FAILED (exit $rc; see $work/fuzz.log)"
    grep -m 3 -E 'ERROR: |broken guarantee|runtime error' "$work/fuzz.log" >&2 || true
  fi
  echo "$line"
  summary+=("$line")
done

echo
echo "fuzz.sh summary (${seconds}s per target; artifacts in $build/artifacts/):"
printf '%s\n' "${summary[@]}"
exit "$status"
