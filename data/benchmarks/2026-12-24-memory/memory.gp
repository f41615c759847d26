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
