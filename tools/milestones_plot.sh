#!/usr/bin/env bash
# The milestones of a training run against generation, as RUN/milestones/milestones.png:
# top, the learned estimate's mean and min cost ratio against the LIP per plane (below 1
# is cheaper than the LIP); bottom, the viable region's change (%) per plane and
# ‖θ − θ_LIP‖ (right axis). Reads RUN/milestones/milestones.csv (tools/milestone.sh).
# Usage: tools/milestones_plot.sh RUN_DIR
set -euo pipefail
run=${1:?usage: tools/milestones_plot.sh RUN_DIR}
csv=$run/milestones/milestones.csv
[ -f "$csv" ] || { echo "milestones_plot: no $csv (run tools/milestone.sh first)" >&2; exit 2; }
command -v gnuplot > /dev/null || { echo "milestones_plot: gnuplot is not installed" >&2; exit 2; }
rows=$(($(wc -l < "$csv") - 1))
[ "$rows" -ge 1 ] || { echo "milestones_plot: $csv has no milestone rows" >&2; exit 2; }
cd "$run/milestones"
# milestones.csv may gain rows out of order (a milestone rerun); plot them by generation.
{ head -1 milestones.csv; tail -n +2 milestones.csv | sort -t, -k1,1n; } > .milestones_sorted.csv
gnuplot <<'GP'
set terminal pngcairo size 1000,760 font 'sans,11' noenhanced
set output 'milestones.png'
set datafile separator ','
set datafile columnheaders
set multiplot layout 2,1 title "the learned estimate (CMA-ES mean) against the LIP, coarse grid, at each milestone"
set grid
set key outside right top
# both panels share the x extent (the bottom one has a right axis)
set lmargin at screen 0.09
set rmargin at screen 0.62
set xlabel ''
set ylabel 'cost ratio, learned / LIP'
set offsets graph 0.03, graph 0.03, graph 0.1, graph 0.1
plot '.milestones_sorted.csv' using 1:3 with linespoints pt 7 lw 2 lc rgb '#1f77b4' title 'stride x turning, mean', \
     '' using 1:4 with linespoints pt 6 lw 1 dt 2 lc rgb '#1f77b4' title 'stride x turning, min', \
     '' using 1:8 with linespoints pt 5 lw 2 lc rgb '#d62728' title 'stride x incline, mean', \
     '' using 1:9 with linespoints pt 4 lw 1 dt 2 lc rgb '#d62728' title 'stride x incline, min', \
     1 with lines lc rgb '#000000' lw 1 notitle
set xlabel 'generation'
set ylabel 'viable region change (%)'
set y2label '|theta - theta_LIP|'
set ytics nomirror
set y2tics
plot '.milestones_sorted.csv' using 1:7 with linespoints pt 7 lw 2 lc rgb '#1f77b4' title 'stride x turning', \
     '' using 1:12 with linespoints pt 5 lw 2 lc rgb '#d62728' title 'stride x incline', \
     '' using 1:2 axes x1y2 with linespoints pt 9 lw 1.5 lc rgb '#2ca02c' title 'distance to LIP (right)', \
     0 with lines lc rgb '#000000' lw 1 notitle
unset multiplot
GP
rm -f .milestones_sorted.csv
echo "wrote $run/milestones/milestones.png ($rows milestones)"
