#!/usr/bin/env bash
# Learners side by side against rollouts (docs/learning.md, "romrl's learner"): the
# validation return of each run's learned estimate (its validation.csv), and its selection
# signal (generations.csv's signal column, or tools/selection_signal's for a run that has
# none), smoothed over 20 generations. Writes OUT.png (and OUT.gp, the data beside it).
# Usage: tools/learner_study_plot.sh OUT RUN_DIR[=label] [RUN_DIR[=label] ...] [--to ROLLOUTS]
set -euo pipefail
cd "$(dirname "$0")/.."
out=${1:?usage: tools/learner_study_plot.sh OUT RUN_DIR[=label] ... [--to ROLLOUTS]}
shift
to=0
runs=()
while (($#)); do
  if [ "$1" = "--to" ]; then to=${2:?--to needs a number}; shift 2; else runs+=("$1"); shift; fi
done
((${#runs[@]})) || { echo "learner_study_plot: give at least one run" >&2; exit 2; }
command -v gnuplot > /dev/null || { echo "learner_study_plot: gnuplot is not installed" >&2; exit 2; }
sig=${ROMRL_BUILD_DIR:-build}/bin/selection_signal
data=$out.data
mkdir -p "$data"
plotVal="" plotSig="" k=0
colors=('#000000' '#1f77b4' '#d62728' '#2ca02c' '#9467bd' '#ff7f0e' '#8c564b')
for spec in "${runs[@]}"; do
  dir=${spec%%=*}
  label=${spec#*=}
  [ "$label" != "$spec" ] || label=$(basename "$dir")
  [ -f "$dir/generations.csv" ] || { echo "learner_study_plot: no $dir/generations.csv" >&2; exit 2; }
  # generation → cumulative rollouts, and the signal of every generation.
  if head -1 "$dir/generations.csv" | tr ',' '\n' | grep -qx signal; then
    awk -F, 'NR == 1 {for (i = 1; i <= NF; i++) c[$i] = i; next}
      {s += $c["rollouts"]; print $1 "," s "," $c["signal"]}' "$dir/generations.csv" > "$data/$k.gen"
  else
    "$sig" "$dir" --out "$data/$k.sig" > /dev/null
    awk -F, 'FNR == NR {if (FNR > 1) g[$1] = $7; next} FNR == 1 {for (i = 1; i <= NF; i++) c[$i] = i; next}
      {s += $c["rollouts"]; print $1 "," s "," g[$1]}' "$data/$k.sig" "$dir/generations.csv" > "$data/$k.gen"
  fi
  # validation (generation 0 = θ0 at 0 rollouts) at its cumulative rollouts.
  awk -F, 'FNR == NR {r[$1] = $2; next} FNR == 1 {next} {print ($1 == 0 ? 0 : r[$1]) "," $2}' \
    "$data/$k.gen" "$dir/validation.csv" > "$data/$k.val"
  # signal: moving mean over 20 generations (blank cells skipped).
  awk -F, '{if ($3 != "") {q[n % 20] = $3; n++} m = 0; c = (n < 20 ? n : 20); for (i = 0; i < c; i++) m += q[i];
    if (c) print $2 "," m / c}' "$data/$k.gen" > "$data/$k.sigm"
  col=${colors[$((k % ${#colors[@]}))]}
  plotVal+="'$data/$k.val' using 1:2 with linespoints pt 7 ps 0.5 lw 2 lc rgb '$col' title '$label', "
  plotSig+="'$data/$k.sigm' using 1:2 with lines lw 2 lc rgb '$col' title '$label', "
  k=$((k + 1))
done
range="[0:*]"
[ "$to" = 0 ] || range="[0:$to]"
cat > "$out.gp" <<GP
set terminal pngcairo size 1300,800 font 'sans,11' noenhanced
set output '$out.png'
set datafile separator ','
set multiplot layout 2,1 title 'learners from the LIP at equal rollouts'
set grid
set key at screen 0.99, graph 1 right top
set lmargin at screen 0.08
set rmargin at screen 0.62
set xrange $range
set ylabel 'validation return (9 fixed tasks)'
plot ${plotVal%, }
set xlabel 'rollouts'
set ylabel 'selection signal (split-half, 20-gen mean)'
set yrange [-0.1:1]
plot ${plotSig%, }, 0 with lines lc rgb '#888888' notitle
unset multiplot
GP
gnuplot "$out.gp"
echo "wrote $out.png"
