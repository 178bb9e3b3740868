#!/usr/bin/env bash
# Reproduces the paper's experiments (Figs. 8, 9, 10a-d, 11a) with `curv eval` / `curv trace`,
# writes the CSVs to docs/data/, log-scale plots to docs/img/ (gnuplot) and the tables of
# docs/results.md between its "BEGIN/END GENERATED" markers.
# Usage: scripts/paper_figures.sh [--quick | --plots-only]
#   --quick: smaller meshes, for a smoke run; --plots-only: redraw plots and tables from the CSVs.
set -euo pipefail
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
"$root/scripts/install-deps.sh"
configure_and_build Release -DCURV_BUILD_TESTS=OFF >/dev/null
curv="$build_dir/apps/curv"
data="$root/docs/data"; img="$root/docs/img"
mkdir -p "$data" "$img"

sizes="2000,8000,32000,128000"
torus_n=10000
if [[ "${1:-}" == "--quick" ]]; then sizes="2000,8000"; torus_n=4000; fi
methods="${CURV_FIG_METHODS:-$("$curv" methods --mesh)}"
cloud_methods="${CURV_FIG_CLOUD_METHODS:-$("$curv" methods --cloud)}"

run() { echo "+ curv $*" >&2; "$curv" "$@"; }
if [[ "${1:-}" == "--plots-only" ]]; then run() { :; }; fi
run eval -q -s torus -t regular -n "$torus_n" --noise 0,0.02,0.05,0.1,0.2,0.5,1 -m "$methods" --csv "$data/fig10a.csv" >/dev/null
run eval -q -s torus -t irregular -n "$sizes" --noise 0.02 -m "$methods" --csv "$data/fig10b.csv" >/dev/null
run eval -q -s helicoid -t irregular -n "$sizes" --noise 0.02 -m "$methods" --csv "$data/fig10c.csv" >/dev/null
# The data-chosen radius of the normal re-estimation (--region-scale auto), and the slivers
# tessellation (5% near-duplicate vertices) at 32K.
run eval -q -s torus -t irregular -n "$sizes" --noise 0.02 -m robust,robust-edge --region-scale auto --csv "$data/fig10b_auto.csv" >/dev/null
run eval -q -s helicoid -t irregular -n "$sizes" --noise 0.02 -m robust,robust-edge --region-scale auto --csv "$data/fig10c_auto.csv" >/dev/null
run eval -q -s torus -t regular -n "$torus_n" --noise 0,0.02,0.05,0.1,0.2,0.5,1 -m robust,robust-edge --region-scale auto --csv "$data/fig10a_auto.csv" >/dev/null
run eval -q -s torus,helicoid -t slivers -n 32000 --noise 0.02 -m robust,robust-edge,rusinkiewicz --csv "$data/slivers.csv" >/dev/null
run eval -q -s torus,helicoid -t slivers -n 32000 --noise 0.02 -m robust,robust-edge --region-scale auto --csv "$data/slivers_auto.csv" >/dev/null
run eval -q -s monkey-saddle -t mixed -n "$sizes" --noise 0 -m "$methods" --csv "$data/fig10d.csv" >/dev/null
run eval -q -s helicoid -t irregular -n "$sizes" --noise 0 --point-cloud --normals pca -m "$cloud_methods" --csv "$data/fig11a.csv" >/dev/null
run trace -q -s torus -t regular -n "$torus_n" --noise 0.2 --csv "$data/fig8.csv" >/dev/null
run eval -q -s torus -t regular -n "$torus_n" --noise 0.1 -m rusinkiewicz --normals max,robust:1 --csv "$data/fig9.csv" >/dev/null

# Log-scale plots: the larger of the RMS errors of k1 and k2 against the x column, a line per
# method (and per normal pipeline when a CSV has several).
plot() {  # plot CSV XCOL YLABEL TITLE OUT [logx]
  local csv="$1" xcol="$2" ylabel="$3" title="$4" out="$5" logx="${6:-}"
  local x=4; [[ $xcol == noise ]] && x=5
  local tmp; tmp=$(mktemp -d)
  local series; series=$(awk -F, 'NR>1 {print $7 "@" $17}' "$csv" | awk '!seen[$0]++')
  local cmd="plot " first=1 i=0
  for sname in $series; do
    local m="${sname%@*}" nrm="${sname#*@}" label="${sname%@*}"
    [[ "$nrm" != auto ]] && label="$m ($nrm normals)"
    awk -F, -v m="$m" -v n="$nrm" -v x="$x" 'NR>1 && $7==m && $17==n {print $x, ($8 > $9 ? $8 : $9)}' "$csv" > "$tmp/$i.dat"
    [[ $first == 1 ]] || cmd+=", "
    first=0
    cmd+="'$tmp/$i.dat' using 1:2 with linespoints lw 2 title '$label'"
    i=$((i + 1))
  done
  local extra="${csv%.csv}_auto.csv"  # the same methods with --region-scale auto
  if [[ -f "$extra" ]]; then
    for m in $(awk -F, 'NR>1 {print $7}' "$extra" | awk '!seen[$0]++'); do
      awk -F, -v m="$m" -v x="$x" 'NR>1 && $7==m {print $x, ($8 > $9 ? $8 : $9)}' "$extra" > "$tmp/$i.dat"
      cmd+=", '$tmp/$i.dat' using 1:2 with linespoints lw 2 dt 2 title '$m (region auto)'"
      i=$((i + 1))
    done
  fi
  {
    echo "set terminal pngcairo size 800,560 font 'sans,11' noenhanced"
    echo "set output '$out'"
    echo "set logscale y"; [[ -n "$logx" ]] && echo "set logscale x"
    echo "set grid; set key outside right; set title '$title'"
    echo "set xlabel '$xcol'; set ylabel '$ylabel'"
    echo "$cmd"
  } | gnuplot
  rm -rf "$tmp"
}
plot "$data/fig10a.csv" noise "RMS error (max of k1, k2)" "Fig. 10a: regular torus, noise" "$img/fig10a.png"
plot "$data/fig10b.csv" vertices "RMS error (max of k1, k2)" "Fig. 10b: irregular torus, 2% noise" "$img/fig10b.png" logx
plot "$data/fig10c.csv" vertices "RMS error (max of k1, k2)" "Fig. 10c: irregular helicoid, 2% noise" "$img/fig10c.png" logx
plot "$data/fig10d.csv" vertices "RMS error (max of k1, k2)" "Fig. 10d: monkey saddle, mixed" "$img/fig10d.png" logx
plot "$data/fig11a.csv" vertices "RMS error (max of k1, k2)" "Fig. 11a: helicoid point cloud" "$img/fig11a.png" logx
gnuplot <<GP
set terminal pngcairo size 800,560 font 'sans,11' noenhanced
set output '$img/fig8.png'
set datafile separator ','
set grid; set title 'Fig. 8: IRLS cost per iteration, torus outer equator, 20% noise'
set xlabel 'iteration'; set ylabel 'cost'; set y2label 'k'; set y2tics
plot '$data/fig8.csv' using 1:2 with linespoints lw 2 title 'cost', \
     '' using 1:3 axes x1y2 with linespoints title 'k1', '' using 1:4 axes x1y2 with linespoints title 'k2'
GP

# Markdown tables from the CSVs, into docs/results.md between the markers.
table() {  # table CSV TITLE
  echo "#### $2"
  echo
  echo "| surface | tess | V | noise | normals | method | RMS k1 | RMS k2 | gross % | failed | normal err (deg) | us/vertex |"
  echo "|---|---|---:|---:|---|---|---:|---:|---:|---:|---:|---:|"
  awk -F, 'NR>1 {printf "| %s | %s | %s | %s | %s | %s | %.3g | %.3g | %.2f | %s | %.2f | %.1f |\n", $1,$2,$4,$5,$17,$7,$8,$9,$11,$12,$13,$16}' "$1"
  echo
}
gen="$data/generated.md"
{
  table "$data/fig10a.csv" "Fig. 10a: regular torus (R = 4, r = 1), increasing noise"
  table "$data/fig10b.csv" "Fig. 10b: irregular torus, 2% noise, increasing resolution"
  table "$data/fig10c.csv" "Fig. 10c: irregular helicoid, 2% noise, increasing resolution"
  table "$data/fig10a_auto.csv" "Fig. 10a with --region-scale auto"
  table "$data/fig10b_auto.csv" "Fig. 10b with --region-scale auto"
  table "$data/fig10c_auto.csv" "Fig. 10c with --region-scale auto"
  table "$data/slivers.csv" "Slivers tessellation (5% near-duplicate vertices), 2% noise, 32K"
  table "$data/slivers_auto.csv" "Slivers tessellation with --region-scale auto"
  table "$data/fig10d.csv" "Fig. 10d: monkey saddle, mixed tessellation, no noise"
  table "$data/fig11a.csv" "Fig. 11a: helicoid point cloud (PCA normals)"
  table "$data/fig9.csv" "Fig. 9: normal error of Max (1999) normals and of the re-estimated normals, 10% noise"
  echo "#### Fig. 8: IRLS at the outer-equator vertex of the torus, 20% noise (truth (1.0, 0.2))"
  echo
  echo "| iteration | cost | k1 | k2 |"; echo "|---:|---:|---:|---:|"
  awk -F, 'NR>1 {printf "| %s | %.6g | %.4f | %.4f |\n", $1,$2,$3,$4}' "$data/fig8.csv"
} > "$gen"
results="$root/docs/results.md"
if [[ -f "$results" ]] && grep -q 'BEGIN GENERATED' "$results"; then
  awk -v gen="$gen" '
    /BEGIN GENERATED/ {print; while ((getline line < gen) > 0) print line; skip=1; next}
    /END GENERATED/ {skip=0}
    !skip {print}' "$results" > "$results.tmp" && mv "$results.tmp" "$results"
fi
echo "figures: $img; tables: $gen"
