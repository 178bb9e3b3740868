#!/usr/bin/env bash
# Quick start, part 1: installs what is missing, builds Release, runs the main job on the bundled
# example (from the command line and from Python) and writes its outputs to out/.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
"$root/scripts/install-deps.sh"
configure_and_build Release -DCURV_BUILD_TESTS=OFF
curv="$build_dir/apps/curv"
out="$root/out"
mkdir -p "$out"
example="$root/examples/fandisk.off"

bust="$root/examples/nefertiti_lowres.obj"

echo "== curvature of the fandisk (PLY for MeshLab, CSV)"
"$curv" estimate "$example" -o "$out/fandisk_curvature.ply" --csv "$out/fandisk_curvature.csv" --derivatives

echo "== line drawings of the Nefertiti bust, one per estimator, and the comparison sheet"
for m in rusinkiewicz robust cubic; do
  "$curv" render "$bust" --method "$m" -o "$out/nefertiti_$m.png" --svg "$out/nefertiti_$m.svg" \
    --stats "$out/nefertiti_$m.json"
done
"$curv" render "$bust" --compare robust,rusinkiewicz,cubic -o "$out/nefertiti_compare.png" \
  --stats "$out/nefertiti_compare.json"

echo "== the fandisk segmented into regions of near-constant curvature (labels, coloured PLY, picture)"
"$curv" segment "$example" -o "$out/fandisk.seg" --ply "$out/fandisk_segments.ply" \
  --png "$out/fandisk_segments.png" --view 150,-40 --json "$out/fandisk_segments.json"

echo "== the estimators compared on the fandisk: a report (open out/report/index.html)"
"$curv" compare "$example" --methods robust,rusinkiewicz,normal-cycle,cubic --view 150,-40 -o "$out/report" -q

echo "== the fandisk's curvature from Python (examples/python/curvature_histogram.py): a histogram"
PYTHONPATH="$build_dir/python" "$python" "$root/examples/python/curvature_histogram.py" "$example" \
  "$out/fandisk_curvature_histogram.png"

echo
echo "curv demo: outputs in $out"
ls -1 "$out" | sed 's/^/  /'
echo "Look at out/nefertiti_compare.png, out/report/index.html and"
echo "out/fandisk_curvature_histogram.png; open out/fandisk_curvature.ply in MeshLab (colour = mean"
echo "curvature). From Python: PYTHONPATH=$build_dir/python $python -c 'import curv; help(curv)'"
