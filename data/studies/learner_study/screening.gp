set terminal pngcairo size 1300,800 font 'sans,11' noenhanced
set output 'data/studies/learner_study/screening.png'
set datafile separator ','
set multiplot layout 2,1 title 'learners from the LIP at equal rollouts'
set grid
set key at screen 0.99, graph 1 right top
set lmargin at screen 0.08
set rmargin at screen 0.62
set xrange [0:20200]
set ylabel 'validation return (9 fixed tasks)'
plot 'data/studies/learner_study/screening.data/0.val' using 1:2 with linespoints pt 7 ps 0.5 lw 2 lc rgb '#000000' title 'paper CMA-ES, sigma0 4e-3, mean return', 'data/studies/learner_study/screening.data/1.val' using 1:2 with linespoints pt 7 ps 0.5 lw 2 lc rgb '#1f77b4' title 'CMA-ES sigma0 3e-2, mean return', 'data/studies/learner_study/screening.data/2.val' using 1:2 with linespoints pt 7 ps 0.5 lw 2 lc rgb '#d62728' title 'CMA-ES sigma0 3e-2, task ranks', 'data/studies/learner_study/screening.data/3.val' using 1:2 with linespoints pt 7 ps 0.5 lw 2 lc rgb '#2ca02c' title 'sep-CMA-ES sigma0 3e-2, task ranks', 'data/studies/learner_study/screening.data/4.val' using 1:2 with linespoints pt 7 ps 0.5 lw 2 lc rgb '#9467bd' title 'CMA-ES sigma0 1e-2, task ranks', 'data/studies/learner_study/screening.data/5.val' using 1:2 with linespoints pt 7 ps 0.5 lw 2 lc rgb '#ff7f0e' title 'sep-CMA-ES sigma0 1e-2, task ranks'
set xlabel 'rollouts'
set ylabel 'selection signal (split-half, 20-gen mean)'
set yrange [-0.1:1]
plot 'data/studies/learner_study/screening.data/0.sigm' using 1:2 with lines lw 2 lc rgb '#000000' title 'paper CMA-ES, sigma0 4e-3, mean return', 'data/studies/learner_study/screening.data/1.sigm' using 1:2 with lines lw 2 lc rgb '#1f77b4' title 'CMA-ES sigma0 3e-2, mean return', 'data/studies/learner_study/screening.data/2.sigm' using 1:2 with lines lw 2 lc rgb '#d62728' title 'CMA-ES sigma0 3e-2, task ranks', 'data/studies/learner_study/screening.data/3.sigm' using 1:2 with lines lw 2 lc rgb '#2ca02c' title 'sep-CMA-ES sigma0 3e-2, task ranks', 'data/studies/learner_study/screening.data/4.sigm' using 1:2 with lines lw 2 lc rgb '#9467bd' title 'CMA-ES sigma0 1e-2, task ranks', 'data/studies/learner_study/screening.data/5.sigm' using 1:2 with lines lw 2 lc rgb '#ff7f0e' title 'sep-CMA-ES sigma0 1e-2, task ranks', 0 with lines lc rgb '#888888' notitle
unset multiplot
