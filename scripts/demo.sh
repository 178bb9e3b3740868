#!/usr/bin/env bash
# Quick start, part 1: installs what is missing, builds Release, runs the main job on the bundled
# example and writes its outputs to out/.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
"$root/scripts/install-deps.sh"
configure_and_build Release -DCURV_BUILD_TESTS=OFF
curv="$build_dir/apps/curv"
out="$root/out"
mkdir -p "$out"
example="$root/examples/fandisk.off"

"$curv" estimate "$example" -o "$out/fandisk_curvature.ply" --csv "$out/fandisk_curvature.csv" --derivatives

echo
echo "curv demo: outputs in $out"
ls -1 "$out" | sed 's/^/  /'
echo "Open out/fandisk_curvature.ply in MeshLab: vertices are coloured by mean curvature (quality)."
