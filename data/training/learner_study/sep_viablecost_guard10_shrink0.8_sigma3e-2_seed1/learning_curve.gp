# romrl figure; render with: cd data/training/learner_study/sep_viablecost_guard10_shrink0.8_sigma3e-2_seed1 && gnuplot learning_curve.gp
set terminal pngcairo size 1100,800 font 'sans,11'
set output 'learning_curve.png'
# data: generations.csv (one row per generation)
set datafile separator ','
set datafile columnheaders
set multiplot title 'learning curve'
# both panels share the x extent; the keys sit right of the right axes
set lmargin at screen 0.08
set rmargin at screen 0.72
set tmargin at screen 0.93
set bmargin at screen 0.55
set grid
set key at screen 0.995, screen 0.93 right top box
set autoscale xfix
# top: returns (left axis), sigma (right axis, log)
set ylabel 'return'
set y2label 'sigma'
set logscale y2
set format y2 '%.0e'
set ytics nomirror
set y2tics
set xlabel ''
plot 'generations.csv' using 1:2 with lines lw 2 lc rgb '#1f77b4' title 'best', \
     '' using 1:3 with lines lw 1.5 lc rgb '#2ca02c' title 'mean', \
     '' using 1:4 with lines lw 1.5 dt 2 lc rgb '#9467bd' title 'median', \
     '' using 1:5 axes x1y2 with lines lw 1.5 lc rgb '#d62728' title 'sigma (right)', \
     'validation.csv' using 1:2 with linespoints pointtype 7 pointsize 0.8 lw 2.5 lc rgb '#000000' title 'validation (mean θ)'
# bottom: the curriculum (tasks) and the success rate
set tmargin at screen 0.47
set bmargin at screen 0.08
set key at screen 0.995, screen 0.47 right top box
unset logscale y2
set format y2 '%g'
set ylabel 'tasks'
set y2label 'success rate, signal'
set y2range [-1:1.05]
set yrange [0:*]
set xlabel 'generation'
plot 'generations.csv' using 1:6 with steps lw 2 lc rgb '#ff7f0e' title 'active tasks', \
     '' using 1:7 with steps lw 1.5 lc rgb '#8c564b' title 'sampled tasks', \
     '' using 1:8 axes x1y2 with lines lw 1.5 lc rgb '#17becf' title 'success rate (right)', \
     '' using 1:12 axes x1y2 with points pointtype 7 pointsize 0.3 lc rgb '#bcbd22' title 'signal (right)', \
     '' using 1:12 axes x1y2 smooth bezier lw 2 lc rgb '#7f7f00' title 'signal, trend'
unset multiplot
unset output
