# Sourced by the scripts: paths and the configure/build step they share.
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_dir="${CURV_BUILD_DIR:-$root/build}"
jobs="${CURV_JOBS:-$(nproc)}"
# ccache (on in CMakeLists.txt) keyed on paths relative to the checkout, so a fresh clone anywhere
# reuses what an earlier build of the same sources compiled.
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$root}" CCACHE_NOHASHDIR="${CCACHE_NOHASHDIR:-1}"

configure_and_build() {
  local type="$1"; shift
  cmake -S "$root" -B "$build_dir" -G Ninja -DCMAKE_BUILD_TYPE="$type" "$@" >/dev/null
  cmake --build "$build_dir" -j "$jobs"
}
# Debian's interpreter (its numpy, pytest, matplotlib come from the package list), as CMake uses.
python="${CURV_PYTHON:-/usr/bin/python3}"
[[ -x "$python" ]] || python="$(command -v python3)"
