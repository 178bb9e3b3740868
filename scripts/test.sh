#!/usr/bin/env bash
# Quick start, part 2: installs what is missing, builds (Release, warnings as errors) and runs the
# whole GoogleTest suite through ctest.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
"$root/scripts/install-deps.sh"
configure_and_build Release -DCURV_BUILD_TESTS=ON -DCURV_WERROR=ON
cd "$build_dir"
ctest --output-on-failure -j "$jobs" --timeout 900
