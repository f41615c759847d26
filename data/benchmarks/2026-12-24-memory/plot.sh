#!/usr/bin/env bash
# Resident memory of the σ0 study's six training processes over their wall time inside
# generations (generations.csv: seconds, rss_mb, peak_rss_mb), as memory.png (+ memory.csv).
set -euo pipefail
cd "$(dirname "$0")"
study=../../training/sigma0_study
echo "run,generation,hours,rss_mb,peak_rss_mb" > memory.csv
for d in "$study"/sigma*_seed*; do
  r=$(basename "$d")
  awk -F, -v r="$r" 'NR == 1 {for (i = 1; i <= NF; i++) c[$i] = i; next}
    {h += $c["seconds"] / 3600; printf "%s,%s,%.4f,%s,%s\n", r, $1, h, $c["rss_mb"], $c["peak_rss_mb"]}' \
    "$d/generations.csv" >> memory.csv
done
cat > memory.gp <<'GP'
set terminal pngcairo size 1000,500 font ',11'
set output 'memory.png'
set datafile separator ','
set title "train's resident memory, six runs of the sigma0 study (one worker each, paper settings)"
set xlabel 'hours inside generations'
set ylabel 'MB'
set yrange [0:25]
set grid
set key bottom right
plot 'memory.csv' using 3:(strcol(1) eq 'sigma1e-2_seed1' ? $4 : NaN) with lines lw 2 title 'rss, sigma 1e-2 seed 1', \
     '' using 3:(strcol(1) eq 'sigma1e-2_seed1' ? $5 : NaN) with lines lw 2 dt 2 title 'peak rss, same run', \
     '' using 3:(strcol(1) ne 'sigma1e-2_seed1' ? $4 : NaN) with points pt 7 ps 0.3 lc rgb '#999999' title 'rss, the other five runs'
GP
gnuplot memory.gp
echo "wrote memory.png"
