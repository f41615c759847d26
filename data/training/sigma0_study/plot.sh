#!/usr/bin/env bash
# The σ0 study side by side: sigma0_study.png (+ .gp) in this folder, from each run's
# generations.csv and validation.csv. Panels: J per generation (mean over the candidates,
# smoothed over 10 generations), σ, ‖m − θ0‖ of the CMA-ES mean, and the mean's return on
# the fixed validation tasks. Same seed = same colour family, same σ0 = same colour.
set -euo pipefail
cd "$(dirname "$0")"
runs=(sigma4e-3_seed1 sigma4e-3_seed2 sigma1e-2_seed1 sigma1e-2_seed2 sigma3e-2_seed1 sigma3e-2_seed2)
colours=('#1f77b4' '#1f77b4' '#2ca02c' '#2ca02c' '#d62728' '#d62728')
dash=(1 2 1 2 1 2)
plot() {  # file, using-spec, extra
  local first=1 s=""
  for i in "${!runs[@]}"; do
    [ -f "${runs[$i]}/$1" ] || continue
    [ $first -eq 1 ] || s+=", "
    first=0
    s+="'${runs[$i]}/$1' using $2 with lines lw 2 dt ${dash[$i]} lc rgb '${colours[$i]}' title '${runs[$i]//_/ }'"
  done
  echo "plot $s"
}
# J's 10-generation running mean, per run (runs/J10.csv: generation, running mean of mean_return).
for r in "${runs[@]}"; do
  [ -f "$r/generations.csv" ] || continue
  awk -F, 'NR == 1 {for (i = 1; i <= NF; i++) c[$i] = i; print "generation,j10"; next}
           {b[NR % 10] = $c["mean_return"]; n = NR - 1 < 10 ? NR - 1 : 10; s = 0; for (k in b) s += b[k];
            printf "%s,%.6f\n", $1, s / n}' "$r/generations.csv" > "$r/J10.csv"
done
{
  echo "set terminal pngcairo size 1400,1000 font ',11'"
  echo "set output 'sigma0_study.png'"
  echo "set datafile separator ','"
  echo "set datafile columnheaders"
  echo "set multiplot layout 2,2 title 'sigma0 study: the paper settings, 3 step sizes x 2 seeds (solid seed 1, dashed seed 2)'"
  echo "set grid; set key bottom right font ',9'; set xlabel 'generation'"
  echo "set ylabel 'J, mean of the candidates (10-generation running mean)'"
  plot J10.csv '1:2'
  echo "set ylabel 'sigma'; set logscale y; set format y '%.0e'"
  plot generations.csv '1:5'
  echo "unset logscale y; set format y '%g'"
  echo "set ylabel '|m - theta0| (CMA-ES mean)'"
  plot generations.csv '1:10'
  echo "set ylabel 'validation return of the mean (9 fixed tasks)'"
  plot validation.csv '1:2' | sed 's/with lines/with linespoints pointtype 7 pointsize 0.6/g'
  echo "unset multiplot"
} > sigma0_study.gp
gnuplot sigma0_study.gp
echo "wrote $(pwd)/sigma0_study.png"
