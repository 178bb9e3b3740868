#!/usr/bin/env bash
# The whole suite under AddressSanitizer + UndefinedBehaviorSanitizer: configures build-asan
# (RelWithDebInfo, CURV_SANITIZE=ON, warnings as errors), builds everything, runs ctest with leak
# detection on and every sanitizer report fatal. Prints the build and test times and the slowest
# tests. Exits non-zero on a build failure, a failing test or any sanitizer report.
#
#   scripts/sanitize.sh [extra ctest arguments, e.g. -R io]
#
# Environment: CURV_ASAN_BUILD_DIR (default <repo>/build-asan), CURV_JOBS (default nproc).
# LeakSanitizer suppressions: scripts/lsan.supp (libOSMesa's process-lifetime state only).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${CURV_ASAN_BUILD_DIR:-$root/build-asan}"
jobs="${CURV_JOBS:-$(nproc)}"
# ccache (on in CMakeLists.txt) keyed on paths relative to the checkout, so a fresh clone anywhere
# reuses what an earlier build of the same sources compiled.
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$root}" CCACHE_NOHASHDIR="${CCACHE_NOHASHDIR:-1}"

"$root/scripts/install-deps.sh"

# -Wno-error=maybe-uninitialized: g++ 12 with -fsanitize=address reports false
# -Wmaybe-uninitialized inside system headers: OpenMesh's property code (Property.hh push_back,
# reached from tests/io/openmesh_oracle_test.cpp) and libstdc++'s <regex> compiler
# (std_function.h, from report/curv/report/report.cpp and tests/report/report_cli_test.cpp). The warnings stay
# visible; every other warning stays an error.
# -DCURV_BUILD_PYTHON=OFF: the Python module cannot be loaded by the uninstrumented Debian python3
# (the ASan runtime must come first, and the interpreter's own allocations would fill
# LeakSanitizer's report); the Python tests run in the release suite. The library code they reach
# is the code the C++ suites run here.
start=$SECONDS
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCURV_SANITIZE=ON \
  -DCURV_WERROR=ON -DCURV_BUILD_TESTS=ON -DCURV_BUILD_PYTHON=OFF \
  -DCMAKE_CXX_FLAGS=-Wno-error=maybe-uninitialized >/dev/null
cmake --build "$build" -j "$jobs"
built=$SECONDS

# Every report of every process (test executables and the curv processes the CLI tests start,
# whose failures a test may expect) also goes to a file under sanitizer-logs/, checked below.
logs="$build/sanitizer-logs"
rm -rf "$logs"
mkdir -p "$logs"
# intercept_tls_get_addr=0: the sanitizer runtime of g++ 12 (as up to GCC 13 / LLVM 16) takes some
# dynamic TLS blocks of glibc >= 2.25 for pre-2.25 ones, reads a bogus range from them and
# LeakSanitizer's tracer dies at exit ("Tracer caught signal 11", "DTLS .. at 0x4a61-0x800005b63"):
# google/sanitizers#1322. Here it struck `curv segment --png` (OSMesa and the OIIO PNG plugin
# loaded) in 2 runs of 3. Dynamic TLS is then not scanned for pointers, nothing else changes.
export ASAN_OPTIONS="detect_leaks=1:abort_on_error=1:intercept_tls_get_addr=0:log_path=$logs/asan"
export UBSAN_OPTIONS="print_stacktrace=1:halt_on_error=1:log_path=$logs/ubsan"
export LSAN_OPTIONS="suppressions=$root/scripts/lsan.supp:print_suppressions=0"
status=0
# install_and_find_package is left out: it builds a downstream project without -fsanitize against
# the instrumented libcurv.so, which then cannot start (the ASan runtime must be loaded first); it
# tests packaging, which the normal suite covers. Leaner, not left out: under the sanitizers (about
# 10x slower) the stress test over ../shared/data (tests/reliability/stress_shared_data_test.cpp)
# keeps to its smaller files and fewer methods, and names each file it leaves out in a "[ lean ]"
# line of the log; the release suite (scripts/test.sh) runs them all.
(cd "$build" && ctest --output-on-failure -j "$jobs" --timeout 1800 -E '^install_and_find_package$' "$@") 2>&1 |
  tee "$build/ctest.log" || status=$?
tested=$SECONDS

echo
echo "sanitize.sh: build $((built - start)) s, tests $((tested - built)) s, total $((tested - start)) s"
echo "slowest tests under ASan+UBSan:"
# awk, not head: head would leave the pipeline early and sort's SIGPIPE would fail the script
# under pipefail.
grep -E '^ *[0-9]+/[0-9]+ Test +#' "$build/ctest.log" | sed -E 's/.* Test +#[0-9]+: ([^ ]+) .* ([0-9.]+) sec$/\2 \1/' |
  sort -rn | awk 'NR <= 10 {printf "  %8.1f s  %s\n", $1, $2}'
reports=("$logs"/*)
if [[ -e "${reports[0]}" ]]; then
  echo "sanitize.sh: ${#reports[@]} sanitizer report file(s) in $logs:" >&2
  for r in "${reports[@]}"; do
    echo "--- $r" >&2
    grep -m 1 -E 'ERROR: |runtime error:|SUMMARY:' "$r" >&2 || head -n 3 "$r" >&2
  done
  status=1
else
  echo "sanitize.sh: no sanitizer reports"
fi
exit "$status"
